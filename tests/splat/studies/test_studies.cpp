/// `splat reference`, `splat compare` and `splat study ...` run as a user would, on small scenes:
/// each writes the files it promises, with numbers that mean what they say.

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/image/image_io.hpp"
#include "core/measure/comparison.hpp"
#include "core/measure/grating.hpp"
#include "helpers.hpp"
#include "splat/studies/grating_measure.hpp"

using namespace splat;
namespace fs = std::filesystem;

TEST_SUITE_BEGIN("e2e");

namespace {

const std::string kScenes = std::string(SPLAT_SOURCE_DIR) + "/scenes/";

int lines_of(const fs::path& file) {
  std::ifstream in(file);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

void write_linear_png(const std::string& path, const Image& img) {
  WriteOptions wo;
  wo.channels = 3;
  wo.colorspace = ColorSpace::linear;
  write_image(path, img, wo);
}

}  // namespace

TEST_CASE("compare: PNG against PNG scores the stored values, and says so in --json") {
  const std::string dir = test::temp_folder("compare");
  const Image a = test::noise_image(64, 48, 5);
  Image b = a;
  for (size_t i = 0; i < b.pixel_count(); ++i)
    for (int ch = 0; ch < 3; ++ch) b.data()[i][ch] = 0.8f * b.data()[i][ch] + 0.1f;
  write_linear_png(dir + "/a.png", a);
  write_linear_png(dir + "/b.png", b);
  const test::RunResult r = test::run_tool(fmt::format("compare {0}/a.png {0}/b.png --json", dir));
  REQUIRE(r.exit_code == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const Comparison c =
      compare_images(read_image(dir + "/a.png", ColorSpace::linear).image,
                     read_image(dir + "/b.png", ColorSpace::linear).image, {}, 4, Luma::rec709);
  CHECK(j["space"] == "stored");
  CHECK(j["all"]["psnr_db"].get<double>() == doctest::Approx(c.all.psnr).epsilon(1e-9));
  CHECK(j["all"]["ssim"].get<double>() == doctest::Approx(c.all.ssim).epsilon(1e-9));
  CHECK(j["all"]["psnr_db"].get<double>() < 30);  // a real difference
  // Identical images: PSNR has no finite value, and JSON says null rather than a number.
  const test::RunResult same = test::run_tool(fmt::format("compare {0}/a.png {0}/a.png --json", dir));
  REQUIRE(same.exit_code == 0);
  CHECK(nlohmann::json::parse(same.out)["all"]["psnr_db"].is_null());
  CHECK(nlohmann::json::parse(same.out)["all"]["ssim"].get<double>() == doctest::Approx(1.0).epsilon(1e-12));

  write_linear_png(dir + "/small.png", test::noise_image(32, 48, 5));
  const test::RunResult mismatch = test::run_tool(fmt::format("compare {0}/a.png {0}/small.png", dir));
  CHECK(mismatch.exit_code == 1);
  CHECK(mismatch.err.find("a.png") != std::string::npos);
  CHECK(test::run_tool(fmt::format("compare {0}/a.png {0}/b.png --space cmyk", dir)).exit_code == 2);
  CHECK(test::run_tool(fmt::format("compare {0}/a.png {0}/b.png --mask boundary", dir)).exit_code == 1);
}

TEST_CASE("reference and compare on a scene: band from the scene's edges, distance CSV, heat-map") {
  const std::string dir = test::temp_folder("ref-compare");
  const std::string scene = kScenes + "occlusion.json", size = "--set camera.width=80 --set camera.height=64";
  REQUIRE(test::run_tool(fmt::format("reference {} {} --spp 4 -o {}/ref.exr --quiet", scene, size, dir))
              .exit_code == 0);
  REQUIRE(
      test::run_tool(fmt::format("render {} {} --mapping forward -o {}/fwd.exr --quiet", scene, size, dir))
          .exit_code == 0);
  const test::RunResult r = test::run_tool(fmt::format(
      "compare {0}/fwd.exr {0}/ref.exr --scene {1} {2} --csv {0}/bins.csv --heatmap {0}/heat.png --json", dir,
      scene, size));
  REQUIRE(r.exit_code == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j["has_boundary"] == true);
  CHECK(j["space"] == "stored");  // EXR against EXR: linear, as stored
  CHECK(j["boundary"]["pixels"].get<int>() > 200);
  CHECK(j["interior"]["pixels"].get<int>() + j["boundary"]["pixels"].get<int>() == 80 * 64);
  // Forward mapping leaks at the boundary: the band is worse than the interior.
  CHECK(j["boundary"]["mse"].get<double>() > 2 * j["interior"]["mse"].get<double>());
  CHECK(lines_of(dir + "/bins.csv") == 1 + kDistanceBins + 1);
  CHECK(fs::file_size(dir + "/heat.png") > 1000);
  // The EXR reference states how it was made and holds the undersampling map.
  const LoadedImage ref = read_image(dir + "/ref.exr", ColorSpace::linear);
  CHECK(ref.image.width() == 80);
}

TEST_CASE("reference of a warp: the warp job with the supersample filter") {
  const std::string dir = test::temp_folder("ref-warp");
  write_linear_png(dir + "/in.png", test::noise_image(32, 32, 2));
  const test::RunResult r = test::run_tool(fmt::format(
      "reference {0}/in.png --homography \"2 0 0 0 2 0 0 0 1\" --size 16x16 --spp 4 -o {0}/ref.png", dir));
  REQUIRE(r.exit_code == 0);
  CHECK(read_image(dir + "/ref.png", ColorSpace::linear).image.width() == 16);
  CHECK(test::run_tool(fmt::format("reference {0}/in.png --spp 4 -o {0}/x.png --set a=1", dir)).exit_code ==
        2);
}

TEST_CASE("study boundary: every promised file, and the forward excess lives in the band") {
  const std::string dir = test::temp_folder("study-boundary");
  const test::RunResult r = test::run_tool(fmt::format(
      "study boundary {}occlusion.json -o {} --set camera.width=128 --set camera.height=128 --spp 4 --quiet",
      kScenes, dir));
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  for (const char* f :
       {"reference.png", "band.png", "summary.md", "summary.json", "error_by_distance.csv",
        "error_by_distance.gp", "error_by_distance.png", "index.html", "backward.png", "backward.error.png",
        "forward-normalize.png", "forward-normalize.weight.png", "forward-normalize.leakage.png",
        "forward-alpha.png", "forward-clip.png", "forward-fuzzy.png", "forward-novis.png"})
    CHECK_MESSAGE(fs::exists(fs::path(dir) / f), f);
  std::ifstream in(dir + "/summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  const nlohmann::json& paper = s["variants"][1];
  REQUIRE(paper["variant"] == "forward-normalize");
  CHECK(paper["excess_over_backward"].get<double>() > 0);
  CHECK(paper["excess_share_in_band"].get<double>() > 0.8);
  CHECK(paper["leaking_pixels_band"].get<int>() > 5 * paper["leaking_pixels_interior"].get<int>());
  // The remedies beat the paper's normalization in the band.
  for (int k : {2, 4})
    CHECK(s["variants"][k]["scores"]["boundary"]["psnr_db"].get<double>() >
          paper["scores"]["boundary"]["psnr_db"].get<double>() + 3);
}

TEST_CASE("study kernels: Fig. 1, the responses, and a grating table that re-measures from its own outputs") {
  const std::string dir = test::temp_folder("study-kernels");
  const test::RunResult r = test::run_tool(fmt::format("study kernels -o {} --filters \"jsinc;ewa\"", dir));
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  for (const char* f : {"fig1_profiles.png", "fig1_spectra.png", "fig1_sinc_2d.png", "fig1_gaussian_2d.png",
                        "frequency_response_m2.png", "frequency_response_m2.gp", "grating_table.csv",
                        "grating_table.md", "summary.json"})
    CHECK_MESSAGE(fs::exists(fs::path(dir) / f), f);
  std::ifstream in(dir + "/summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  // 2 filters x 2 mappings x (m=1: 4, m=2 and 4: 7 frequencies) x 2 angles x 2 axes
  CHECK(s["cases"].size() == 2 * 2 * (4 + 7 + 7) * 2 * 2);
  int checked = 0;
  for (const auto& c : s["cases"]) {
    if (c["minification"].get<double>() != 2.0) continue;
    // Fit the stored window again: it must give the table's number.
    const Image window = read_image(dir + "/" + c["file"].get<std::string>(), ColorSpace::linear).image;
    const double f = c["frequency"].get<double>();
    const Vec2 freq = c["axis"] == "s" ? Vec2(f, 0) : Vec2(0, f);
    const GratingFit fit = fit_grating(window, freq, Tile{0, 0, window.width(), window.height()});
    const double v = c["measure"] == "gain" ? passband_gain(fit, kGratingAmplitude)
                                            : aliasing_residual(fit, kGratingAmplitude);
    REQUIRE(v == doctest::Approx(c["value"].get<double>()).epsilon(1e-4));
    ++checked;
  }
  CHECK(checked == 2 * 2 * 7 * 2 * 2);
}

TEST_CASE("study sweep: shards gather into one table and montage, and a missing shard is an error") {
  const std::string dir = test::temp_folder("study-sweep");
  const std::string grid = fmt::format(
      "study sweep --scenes \"{}plane-zoneplate.json\" --filters \"jsinc:radius={{2,3}};trilinear\" --set "
      "camera.width=64 --set camera.height=64 --spp 2 -o {} --quiet",
      kScenes, dir);
  REQUIRE(test::run_tool(grid + " --shard 0/2").exit_code == 0);
  CHECK(test::run_tool(grid + " --merge").exit_code == 1);  // shard 1 has not run
  REQUIRE(test::run_tool(grid + " --shard 1/2").exit_code == 0);
  REQUIRE(test::run_tool(grid + " --merge").exit_code == 0);
  CHECK(lines_of(dir + "/sweep.csv") == 1 + 5);  // jsinc r2, r3 both ways; trilinear backward only
  CHECK(fs::exists(dir + "/montage.png"));
  CHECK(fs::exists(dir + "/sweep.md"));
  CHECK(test::run_tool(grid + " --shard 2/2").exit_code == 2);
  // The merge writes a run of one shard's files: the page, the tables and the montage byte for
  // byte; sweep.csv but for its seconds column, each cell's render time, which no two runs share.
  const std::string local = test::temp_folder("study-sweep-local");
  REQUIRE(test::run_tool(fmt::format("study sweep --scenes \"{}plane-zoneplate.json\" --filters "
                                     "\"jsinc:radius={{2,3}};trilinear\" --set camera.width=64 --set "
                                     "camera.height=64 --spp 2 -o {} --quiet",
                                     kScenes, local))
              .exit_code == 0);
  for (const char* f : {"index.html", "sweep.md", "summary.md", "montage.png"})
    CHECK_MESSAGE(test::read_file(local + "/" + f) == test::read_file(dir + "/" + f), f);
  auto without_seconds = [](const std::string& csv) {
    std::string out, line;
    std::istringstream in(csv);
    while (std::getline(in, line)) {
      // the 13th of 14 fields (the scene and filter, quoted, hold no comma here)
      size_t at = 0;
      for (int k = 0; k < 12; ++k) at = line.find(',', at) + 1;
      out += line.substr(0, at) + line.substr(line.find(',', at)) + "\n";
    }
    return out;
  };
  CHECK(without_seconds(test::read_file(local + "/sweep.csv")) ==
        without_seconds(test::read_file(dir + "/sweep.csv")));
  CHECK(test::read_file(dir + "/index.html").find("shard-") == std::string::npos);
}

TEST_CASE("study figure2: one labeled montage and the scores of every panel") {
  const std::string dir = test::temp_folder("study-figure2");
  const test::RunResult r =
      test::run_tool(fmt::format("study figure2 --scene {}bunny-text.json --set camera.width=96 --set "
                                 "camera.height=96 --spp 2 -o {} --quiet",
                                 kScenes, dir));
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  CHECK(fs::exists(dir + "/figure2.png"));
  std::ifstream in(dir + "/summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  CHECK(s["panels"].size() == 9);
  for (const auto& p : s["panels"]) {
    CHECK(p["scores"]["all"]["psnr_db"].get<double>() > 5);
    CHECK(fs::exists(fs::path(dir) / p["image"].get<std::string>()));
  }
}

TEST_CASE("a study without gnuplot still writes its summary and index.html, and says which plot is missing") {
  const std::string dir = test::temp_folder("study-no-gnuplot");
  // PATH without gnuplot: the shell the plot runs in finds none.
  const std::string cmd = fmt::format(
      "PATH=/nonexistent {} study boundary {}occlusion.json -o {} --set camera.width=64 --set "
      "camera.height=64 "
      "--spp 2 --quiet > {}/out.txt 2> {}/err.txt",
      SPLAT_EXE, kScenes, dir, dir, dir);
  REQUIRE(std::system(cmd.c_str()) == 0);
  CHECK_FALSE(fs::exists(fs::path(dir) / "error_by_distance.png"));
  CHECK(fs::exists(fs::path(dir) / "error_by_distance.gp"));
  const std::string md = test::read_file(dir + "/summary.md");
  CHECK(md.find("## Plots not drawn") != std::string::npos);
  CHECK(md.find("`error_by_distance.png`: gnuplot failed or is not installed") != std::string::npos);
  CHECK(md.find("| forward-normalize |") != std::string::npos);  // the study's table is all there
  const std::string html = test::read_file(dir + "/index.html");
  CHECK(html.find("<!DOCTYPE html>") == 0);
  CHECK(html.find("<img src=\"forward-normalize.weight.png\"") != std::string::npos);
  CHECK(html.find("<td>forward-normalize</td>") != std::string::npos);
  CHECK(html.find("<h2>Plots not drawn</h2>") != std::string::npos);
  CHECK(html.find("<a href=\"summary.json\">") != std::string::npos);
}

TEST_CASE("study boundary on a point cloud: its forward variants against the reference alone") {
  const std::string dir = test::temp_folder("study-boundary-points");
  const test::RunResult r = test::run_tool(fmt::format(
      "study boundary {}bunny-points.json --set camera.width=96 --set camera.height=96 --spp 2 -o {} --quiet",
      kScenes, dir));
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  std::ifstream in(dir + "/summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  REQUIRE(s["variants"].size() == 6);
  for (const auto& v : s["variants"]) {
    CHECK(v["mapping"] == "forward");
    CHECK(v["excess_over_backward"].is_null());
  }
  CHECK(s["variants"][0]["scores"]["interior"]["psnr_db"].get<double>() > 20);
  CHECK(!fs::exists(dir + "/backward.png"));
}

TEST_CASE(
    "study zoom: every Gaussian filter at every scale against its reference, with a table, plot and "
    "montage") {
  const std::string dir = test::temp_folder("zoom");
  const test::RunResult r = test::run_tool(
      fmt::format("study zoom {}gaussian-grating.json -o {} --set camera.width=96 --set camera.height=72 "
                  "--scales \"0.25;1;2\" --spp 2 --quiet",
                  kScenes, dir));
  REQUIRE_MESSAGE(r.exit_code == 0, r.err);
  CHECK(lines_of(fs::path(dir) / "zoom.csv") == 1 + 3 * 6);  // 3 scales x 6 filters
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir + "/summary.json"));
  CHECK(j["filters"].size() == 6);
  CHECK(j["winners"].size() == 3);
  for (const auto& row : j["rows"]) CHECK(row["psnr_db"].get<double>() > 5);
  CHECK(fs::exists(fs::path(dir) / "montage.png"));
  CHECK(fs::exists(fs::path(dir) / "index.html"));
  CHECK(fs::exists(fs::path(dir) / "renders" / "analytic-x0.25.png"));
  // A mesh scene is refused in one line.
  const test::RunResult m =
      test::run_tool(fmt::format("study zoom {}plane-checker.json -o {}/m", kScenes, dir));
  CHECK(m.exit_code == 1);
  CHECK(m.err.find("the zoom study is of Gaussian splat scenes") != std::string::npos);
}

TEST_SUITE_END();
