/// The tool run on scenes as a user runs it: renders byte-identical for any thread count, bad
/// scenes refused with one located line, and the docs' filter table against the registry.

#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/filters/filter_registry.hpp"
#include "core/image/image_io.hpp"
#include "helpers.hpp"
#include "splat/version.hpp"

#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfMatrixAttribute.h>

using namespace splat;
namespace fs = std::filesystem;

TEST_SUITE_BEGIN("e2e");

TEST_CASE("splat render --mapping forward is byte-identical for 1 and 2 threads") {
  const std::string d = test::temp_folder("fwd-threads");
  const std::string scene = std::string(SPLAT_SOURCE_DIR) + "/scenes/occlusion.json";
  const std::string common = "render " + scene +
                             " --mapping forward --set camera.width=96 --set camera.height=96 "
                             "--quiet --aov weight,count";
  REQUIRE(test::run_tool(common + " --threads 1 -o " + d + "/a.exr").exit_code == 0);
  REQUIRE(test::run_tool(common + " --threads 2 -o " + d + "/b.exr").exit_code == 0);
  std::ifstream a(d + "/a.exr", std::ios::binary), b(d + "/b.exr", std::ios::binary);
  const std::string sa((std::istreambuf_iterator<char>(a)), {}), sb((std::istreambuf_iterator<char>(b)), {});
  CHECK(sa.size() > 1000);
  CHECK(sa == sb);
}

TEST_CASE("splat render: bad scenes exit 1 with one located line and write nothing") {
  const std::string d = test::temp_folder("scene-cli");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(d + "/" + name) << text;
    return d + "/" + name;
  };
  struct Case {
    std::string file, says;
    int code;
  };
  const std::vector<Case> cases = {
      {write("malformed.json", "{\"camera\": {\"eye\": [0, 0, 1],,}}"), "malformed.json:1:", 1},
      {write("nomesh.json",
             R"({"objects": [{"mesh": {"file": "missing.obj"}, "texture": {"procedural": "checker"}}]})"),
       "missing.obj: no such file", 1},
      {write("noproc.json",
             R"({"objects": [{"mesh": {"shape": "cube"}, "texture": {"procedural": "chequer"}}]})"),
       "nomesh", 0},
      {write(
           "badparam.json",
           R"({"objects": [{"mesh": {"shape": "cube", "sise": 2}, "texture": {"procedural": "checker"}}]})"),
       "/objects/0/mesh: unknown parameter 'sise' for 'cube'", 2},
      {write("nouv.json",
             R"({"objects": [{"mesh": {"file": "tri.obj"}, "texture": {"procedural": "checker"}}]})"),
       "/objects/0/uv/source: the mesh has no UVs of its own", 1},
      {d + "/absent.json", "absent.json: no such file", 1},
  };
  std::ofstream(d + "/tri.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  for (const Case& c : cases) {
    if (c.code == 0) continue;
    CAPTURE(c.file);
    const test::RunResult r = test::run_tool("render " + c.file + " -o " + d + "/out.png --quiet");
    CHECK(r.exit_code == c.code);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(r.err.find(c.says) != std::string::npos);
    CHECK_FALSE(fs::exists(d + "/out.png"));
  }
  const test::RunResult r = test::run_tool("render " + d + "/noproc.json -o " + d + "/out.png --quiet");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("unknown procedural texture 'chequer'") != std::string::npos);
}

TEST_CASE("every shipped scene renders (small), byte-identical for 1 and 2 threads, with its AOVs") {
  const std::string d = test::temp_folder("scenes");
  const fs::path scenes = fs::path(SPLAT_SOURCE_DIR) / "scenes";
  int rendered = 0;
  for (const auto& entry : fs::directory_iterator(scenes)) {
    if (entry.path().extension() != ".json") continue;
    CAPTURE(entry.path().string());
    const std::string base = d + "/" + entry.path().stem().string();
    const std::string common =
        "render " + entry.path().string() +
        " --set camera.width=96 --set camera.height=72 --quiet --aov depth,normal,alpha";
    REQUIRE(test::run_tool(common + " --threads 1 -o " + base + "-1.exr").exit_code == 0);
    REQUIRE(test::run_tool(common + " --threads 2 -o " + base + "-2.exr").exit_code == 0);
    CHECK(test::read_file(base + "-1.exr") == test::read_file(base + "-2.exr"));
    REQUIRE(test::run_tool(common + " -o " + base + ".png").exit_code == 0);
    for (const char* aov : {"depth", "normal", "alpha"}) CHECK(fs::exists(base + "." + aov + ".png"));
    const Image img = read_image(base + "-1.exr", ColorSpace::automatic).image;
    CHECK(img.width() == 96);
    CHECK(img.height() == 72);
    double coverage = 0;
    for (size_t i = 0; i < img.pixel_count(); ++i) coverage += img.data()[i].a;
    CHECK(coverage > 0.05 * img.pixel_count());  // the object is in view
    ++rendered;
  }
  CHECK(rendered == 12);
}

TEST_CASE("docs/filters.md's filter table is the one --filter-table prints from the registry") {
  const std::string d = test::temp_folder("filter-table");
  const std::string cmd = std::string(SPLAT_EXE) + " --filter-table > " + d + "/table.md";
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string table = test::read_file(d + "/table.md");
  const std::string doc = test::read_file(SPLAT_SOURCE_DIR "/docs/filters.md");
  const std::string begin = "<!-- filter-table: splat --filter-table -->\n",
                    end = "<!-- end of filter-table -->";
  const size_t a = doc.find(begin), b = doc.find(end);
  REQUIRE(a != std::string::npos);
  REQUIRE(b != std::string::npos);
  INFO("regenerate the table of docs/filters.md with: build/bin/splat --filter-table");
  CHECK(doc.substr(a + begin.size(), b - a - begin.size()) == table);
  // Every entry of the registry has its row, the kernels with both mappings.
  for (const auto& e : filter_registry().entries())
    CHECK(table.find("| `" + e.name + "` | " + (e.has_tag("forward") ? "backward, forward" : "backward") +
                     " |") != std::string::npos);
}

TEST_CASE("SPLAT_ISA=portable forces the portable builds, and the renders are the same bytes") {
  // Both mappings through every dispatched loop: the gather's block sums and sinc rows
  // (backward jsinc), the splatter's exact offsets, jsinc weights and row adds (forward); and the
  // Gaussians' compositors: the affine one's tile loop of 8 lanes (AVX2) and of 4 (SSE2), for the
  // splat and the pixel integral, and the rays' of 4 doubles and of 2.
  const std::string d = test::temp_folder("isa");
  const std::string scenes = std::string(SPLAT_SOURCE_DIR) + "/scenes/";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"backward",
       "occlusion.json --mapping backward --set camera.width=96 --set camera.height=72 --aov depth,normal"},
      {"forward",
       "occlusion.json --mapping forward --set camera.width=96 --set camera.height=72 --aov depth,normal"},
      {"dilate",
       "bunny-gaussians.json --gaussian-filter dilate --set camera.width=160 --set camera.height=120"},
      {"analytic",
       "bunny-gaussians.json --gaussian-filter analytic --set camera.width=160 --set camera.height=120"},
      {"jacobian",
       "bunny-gaussians.json --gaussian-filter jacobian --set render.gaussian_model=ray --set "
       "camera.width=160 "
       "--set camera.height=120"}};
  for (const auto& [name, rest] : cases) {
    CAPTURE(name);
    const std::string args = "render " + scenes + rest + " --quiet";
    const std::string a = d + "/" + name + "-fast.exr", b = d + "/" + name + "-portable.exr";
    REQUIRE(test::run_tool(args + " -o " + a).exit_code == 0);
    const std::string cmd = "SPLAT_ISA=portable " + std::string(SPLAT_EXE) + " " + args + " -o " + b;
    REQUIRE(std::system(cmd.c_str()) == 0);
    CHECK(test::read_file(a).size() > 10000);
    CHECK(test::read_file(a) == test::read_file(b));
  }
}

TEST_CASE("a render's file says how it was made, and --scene-from renders it again, byte for byte") {
  const std::string d = test::temp_folder("provenance");
  const std::string scene = std::string(SPLAT_SOURCE_DIR) + "/scenes/torus-checker.json";
  for (const char* ext : {"exr", "png"}) {
    CAPTURE(ext);
    const std::string a = fmt::format("{}/a.{}", d, ext), b = fmt::format("{}/b.{}", d, ext);
    REQUIRE(
        test::run_tool("render " + scene +
                       " --set camera.width=80 --set camera.height=60 --mapping forward --filter ewa:cutoff=3"
                       " --quiet -o " +
                       a)
            .exit_code == 0);
    CHECK(read_metadata(a, "Software") == "splat " + std::string(version()));
    CHECK(read_metadata(a, "splat:mapping") == "forward");
    CHECK(read_metadata(a, "splat:filter").rfind("ewa:cutoff=3", 0) == 0);
    CHECK(read_metadata(a, "splat:normalization") == "normalize");
    CHECK(read_metadata(a, "splat:visibility") == "mesh-depth");
    const auto json = nlohmann::json::parse(read_metadata(a, "splat:scene_json"));
    CHECK(json["camera"]["width"] == 80);  // the --set, resolved into the scene
    CHECK(json["render"]["mapping"] == "forward");
    CHECK(json["render"]["filter"].get<std::string>().rfind("ewa:cutoff=3", 0) == 0);
    // Run from another folder: the scene's path is stored absolute.
    const std::string again =
        "cd " + d + " && " + SPLAT_EXE + " render --scene-from " + a + " --quiet -o " + b;
    REQUIRE(std::system(again.c_str()) == 0);
    CHECK(test::read_file(a) == test::read_file(b));
  }
  // The camera as OpenEXR's worldToNDC (row vectors): the torus' center, the target, lands at the
  // image's center, at z = 1 / its depth.
  Imf::InputFile in((d + "/a.exr").c_str());
  const auto* ndc = in.header().findTypedAttribute<Imf::M44fAttribute>("worldToNDC");
  REQUIRE(ndc);
  const Imath::M44f& m = ndc->value();
  CHECK(m[3][0] / m[3][3] == doctest::Approx(0.5));
  CHECK(m[3][1] / m[3][3] == doctest::Approx(0.5));
  CHECK(m[3][2] / m[3][3] == doctest::Approx(1 / std::sqrt(2.2 * 2.2 + 2.6 * 2.6)));  // the eye's distance
  // A file splat render did not write is refused with its name.
  const test::RunResult r = test::run_tool("render --scene-from " + d + "/nothing.exr -o " + d + "/c.exr");
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("nothing.exr") != std::string::npos);
  REQUIRE(test::run_tool("texture checker:size=[8,8] -o " + d + "/t.png").exit_code == 0);
  const test::RunResult t = test::run_tool("render --scene-from " + d + "/t.png -o " + d + "/c.exr");
  CHECK(t.exit_code == 1);
  CHECK(t.err.find("t.png: carries no splat:scene_json") != std::string::npos);
  CHECK(test::run_tool("render " + scene + " --scene-from " + d + "/a.exr -o " + d + "/c.exr").exit_code ==
        2);
}

TEST_SUITE_END();
