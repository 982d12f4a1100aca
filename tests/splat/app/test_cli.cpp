/// The built tool, run as a user would: exit codes, one-line errors, no half-written files.

#include <doctest/doctest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/image/image_io.hpp"
#include "helpers.hpp"
#include "mesh/io/gaussian_cloud.hpp"
#include "mesh/io/load.hpp"
#include "mesh/io/point_cloud.hpp"
#include "splat/scene/scene.hpp"

using namespace splat;
namespace fs = std::filesystem;

TEST_SUITE_BEGIN("e2e");

namespace {

int count_lines(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

size_t files_in(const std::string& dir) {
  return static_cast<size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

}  // namespace

TEST_CASE("bad input gives one line on stderr, exit 1 or 2, and writes nothing") {
  const std::string d = test::temp_folder("cli");
  REQUIRE(test::run_tool("texture checker:size=[64,64] -o " + d + "/in.png").exit_code == 0);
  const std::string in = d + "/in.png", out = d + "/out.png";
  const std::string id = " --homography \"1 0 0 0 1 0 0 0 1\"";
  struct Case {
    std::string args;
    int code;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"warp " + d + "/missing.png " + out + id, 1, "missing.png: no such file"},
      {"warp " + in + " " + out + " --filter jsincc" + id, 2, "unknown filter 'jsincc'"},
      {"warp " + in + " " + out + " --filter jsinc:raduis=2" + id, 2, "unknown parameter 'raduis'"},
      {"warp " + in + " " + out + " --filter jsinc:radius=-1" + id, 2, "out of range"},
      {"warp " + in + " " + out + " --homography \"1 2 3 2 4 6 0 0 1\"", 2, "singular"},
      {"warp " + in + " " + out + " --homography \"1 0 0\"", 2, "takes 9 numbers"},
      {"warp " + in + " " + out, 2, "exactly one of --homography and --corners"},
      {"warp " + in + " " + out + " --corners \"0,0 1,1 2,2 3,3\"", 2, "do not determine a homography"},
      {"warp " + in + " " + out + " --size 0x10" + id, 2, "size 0x10"},
      {"warp " + in + " " + out + " --address mirrored" + id, 2, "unknown address mode"},
      {"warp " + in + " " + out + " --colorspace rgb" + id, 2, "unknown colorspace"},
      {"warp " + in + " " + d + "/out.xyz" + id, 2, "no image format"},
      {"warp " + in + " " + d + "/no/dir/out.png" + id, 1, "does not exist"},
      {"warp " + in + " " + out + " --mapping sideways" + id, 2, "unknown mapping"},
      {"warp " + in + " " + out + " --bogus" + id, 2, "--bogus"},
      {"texture checker:checks=0 -o " + out, 2, "out of range"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.args);
    const test::RunResult r = test::run_tool(c.args);
    CHECK(r.exit_code == c.code);
    CHECK(count_lines(r.err) == 1);
    CHECK(r.err.find(c.says) != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
  CHECK(files_in(d) == 1);  // in.png alone: no output, no temporary file
}

TEST_CASE("warp output is byte-identical for --threads 1 and 2, in PNG and EXR") {
  const std::string d = test::temp_folder("threads");
  REQUIRE(test::run_tool("texture zoneplate:size=[256,256] -o " + d + "/in.png").exit_code == 0);
  const std::string corners = " --corners \"60,0 196,0 300,256 -44,256\"";
  for (const std::string filter : {"jsinc", "ewa", "trilinear"}) {
    for (const std::string ext : {"png", "exr"}) {
      CAPTURE(filter);
      const std::string a = d + "/a." + ext, b = d + "/b." + ext;
      REQUIRE(test::run_tool("warp " + d + "/in.png " + a + corners + " --filter " + filter + " --threads 1")
                  .exit_code == 0);
      REQUIRE(test::run_tool("warp " + d + "/in.png " + b + corners + " --filter " + filter + " --threads 2")
                  .exit_code == 0);
      CHECK(test::read_file(a) == test::read_file(b));
    }
  }
}

TEST_CASE("--stats-json reports the stages, the counters and the filter") {
  const std::string d = test::temp_folder("stats");
  REQUIRE(test::run_tool("texture checker:size=[128,128] -o " + d + "/in.png").exit_code == 0);
  // A map whose horizon crosses the output: rows with w <= 0 are counted.
  REQUIRE(test::run_tool("warp " + d + "/in.png " + d +
                         "/out.png --size 64x64 --homography \"1 0 0 0 1 0 0 0.05 -1\" --allow-horizon"
                         " --stats-json " +
                         d + "/s.json")
              .exit_code == 0);
  const auto s = nlohmann::json::parse(test::read_file(d + "/s.json"));
  CHECK(s["pixels"] == 64 * 64);
  CHECK(s["beyond_horizon"] == 64 * 20);  // w = 0.05 (y + 1/2) - 1 <= 0 for y < 20
  CHECK(s["filter"].get<std::string>().rfind("jsinc:radius=3", 0) == 0);
  for (const char* stage : {"load", "filter", "write", "total"})
    CHECK(s["seconds"][stage].get<double>() >= 0);
  CHECK(s["filter_stats"]["texels_read"].get<uint64_t>() > 0);
}

TEST_CASE("a forward render longer than a second shows its progress on a terminal, and none with --quiet") {
  // `script` gives the tool a pseudo-terminal for stderr; the wrapped room (scenes/bench) takes
  // some 2 s forward on 2 cores, past the line's first second.
  const std::string d = test::temp_folder("progress");
  auto run = [&](const std::string& extra) {
    const std::string cmd = "cd " SPLAT_SOURCE_DIR " && script -qec '" SPLAT_EXE
                            " render scenes/bench/room-wrapped.json --mapping forward -o " +
                            d + "/out.png " + extra + "' /dev/null > " + d + "/tty.txt 2>&1";
    REQUIRE(std::system(cmd.c_str()) == 0);
    return test::read_file(d + "/tty.txt");
  };
  const std::string shown = run("");
  INFO(shown);
  CHECK(shown.find("render: ") != std::string::npos);
  CHECK(shown.find("%, ") != std::string::npos);
  CHECK(shown.find("s left") != std::string::npos);
  CHECK(shown.find("render: done in ") != std::string::npos);
  CHECK(run("--quiet").find("render:") == std::string::npos);
}

TEST_CASE("a Gaussian render longer than a second shows its progress on a terminal, and none with --quiet") {
  // The ray model follows a ray a pixel: bunny-gaussians at 4096^2 takes some 3 s on 2 cores.
  const std::string d = test::temp_folder("gaussian-progress");
  auto run = [&](int size, const std::string& extra) {
    const std::string cmd = fmt::format(
        "cd " SPLAT_SOURCE_DIR " && script -qec '" SPLAT_EXE
        " render scenes/bunny-gaussians.json --gaussian-filter jacobian --set render.gaussian_model=ray"
        " --set camera.width={0} --set camera.height={0} -o {1}/out.png {2}' /dev/null > {1}/tty.txt 2>&1",
        size, d, extra);
    REQUIRE(std::system(cmd.c_str()) == 0);
    return test::read_file(d + "/tty.txt");
  };
  const std::string shown = run(4096, "");
  INFO(shown);
  CHECK(shown.find("%, ") != std::string::npos);
  CHECK(shown.find("render: done in ") != std::string::npos);
  CHECK(run(256, "--quiet").find("render:") == std::string::npos);
}

TEST_CASE("--list-filters lists every registry entry with its parameters") {
  const std::string d = test::temp_folder("list");
  const std::string cmd = std::string(SPLAT_EXE) + " --list-filters > " + d + "/list.txt";
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string list = test::read_file(d + "/list.txt");
  for (const auto& e : filter_registry().entries()) CHECK(list.find(e.name + " ") != std::string::npos);
  CHECK(list.find("max_footprint") != std::string::npos);
}

TEST_CASE(
    "--colorspace auto encodes the output the way the input was decoded: identity warps keep the codes") {
  const std::string d = test::temp_folder("colorspace");
  const std::string id = " --homography \"1 0 0 0 1 0 0 0 1\"";
  // An sRGB PNG (decoded, filtered in linear light, encoded) and one that declares itself linear
  // (gAMA 1: neither decoded nor encoded) both come back with their own 8-bit codes.
  REQUIRE(test::run_tool("texture zoneplate:size=[64,64] -o " + d + "/srgb.png").exit_code == 0);
  REQUIRE(test::run_tool("texture zoneplate:size=[64,64] --colorspace linear -o " + d + "/linear.png")
              .exit_code == 0);
  for (const std::string name : {"srgb", "linear"}) {
    CAPTURE(name);
    REQUIRE(test::run_tool("warp " + d + "/" + name + ".png " + d + "/" + name + "-out.png" + id).exit_code ==
            0);
    const Image in = read_image(d + "/" + name + ".png", ColorSpace::linear).image;
    const Image out = read_image(d + "/" + name + "-out.png", ColorSpace::linear).image;
    CHECK(test::max_abs_diff(in, out) < 0.5 / 255);
  }
}

TEST_CASE("bench warp runs end to end on a small size and reports every contender") {
  // A smoke test of the benchmark's plumbing (not its timings): splat only, 64x64, n = 2.
  const std::string d = test::temp_folder("bench");
  const test::RunResult r = test::run_tool(
      "bench warp --size 64 --runs 1 --no-peers --reference-n 2 --filters jsinc,ewa"
      " --dir " +
      d + " --json " + d + "/bench.json");
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(test::read_file(d + "/bench.json"));
  REQUIRE(j["results"].size() == 2);
  for (const auto& row : j["results"]) {
    CHECK(row["seconds"].size() == 1);
    CHECK(row["psnr"].get<double>() > 15.0);  // a sane warp of a zone plate, not noise
    CHECK(row["psnr"].get<double>() < 80.0);  // and not the reference itself
  }
  CHECK(fs::exists(d + "/reference.exr"));
}

TEST_CASE("bench render --quick reports every goal, with each lookup ratio inside its rounds' spread") {
  // The plumbing of the renderer's benchmark (not its timings): child renders, the in-process
  // lookup rounds, the JSON. It reads scenes/ from the repository's folder.
  const std::string d = test::temp_folder("bench-render");
  const std::string cmd = "cd " SPLAT_SOURCE_DIR " && " SPLAT_EXE " bench render --quick --dir " + d +
                          " --json " + d + "/bench.json >" + d + "/out.txt 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  const auto j = nlohmann::json::parse(test::read_file(d + "/bench.json"));
  REQUIRE(j["backward_lookups"].size() == 5);
  // The grazing ground plane's row: the level of detail keeps its interior's weight at 1 (at level
  // 0: 94%) and agrees with backward there (37.5 dB at 256^2 with a 1024^2 texture).
  const double ground = j["ground"]["interior_weight_within_0.05"].get<double>();
  CHECK(ground >= 0.99);
  CHECK(ground <= 1.0);
  CHECK(j["ground"]["forward_over_backward"].get<double>() > 0);
  CHECK(j["ground"]["interior_psnr"].get<double>() > 35);
  CHECK(j["forward_splats_in_view_per_second"].get<double>() > 0);
  // Every filter filters the same pixels of the plane: those it covers, not the background above
  // its horizon (counted once as lookups, they overstated every rate by 1.6x).
  const double lookups = j["backward_lookups"][0]["lookups"].get<double>();
  CHECK(lookups > 0.4 * 256 * 256);
  CHECK(lookups < 0.8 * 256 * 256);
  for (const auto& row : j["backward_lookups"]) {
    INFO(row.dump());
    const std::string filter = row["filter"].get<std::string>();
    CHECK(row["lookups"].get<double>() == lookups);
    const double rate = row["lookups_per_second"].get<double>();
    CHECK(std::isfinite(rate));
    CHECK(rate > 0);
    // Each filter is set against OIIO in its own mode.
    CHECK(row["peer"] == (filter == "trilinear" || filter.find("trilinear") != std::string::npos
                              ? "oiio:mip=trilinear,interp=bilinear"
                              : "oiio"));
    CHECK(std::isfinite(row["vs_oiio_medians"].get<double>()));
  }
  CHECK(j["forward_splats_per_second"].get<double>() > 0);
  // The every-scale cases, forward against backward, and the sampling's own rate.
  REQUIRE(j["every_scale"].size() == 1);
  for (const char* scene : {"room", "room-wrapped", "closeup"}) {
    INFO(scene);
    CHECK(j["every_scale"][0][scene]["forward_over_backward"].get<double>() > 0);
  }
  CHECK(j["every_scale"][0]["bunny_samples_per_second"].get<double>() > 0);
  CHECK(j["bunny"]["forward_over_backward"].get<double>() > 0);
  CHECK(j["bunny"]["forward_over_backward_less_setup"].get<double>() > 0);
  CHECK(std::isfinite(j["exponent_pixels"].get<double>()));
  CHECK(std::isfinite(j["exponent_texels"].get<double>()));
  CHECK(j["memory"].size() == 3);
  for (const char* m : {"backward_256", "forward_256", "forward_512"}) {  // --quick: a quarter of the sizes
    INFO(m);
    REQUIRE(j["memory"].contains(m));
    CHECK(std::isfinite(j["memory"][m]["bytes_per_pixel"].get<double>()));
    CHECK(j["memory"][m]["peak_rss_bytes"].get<double>() > 0);
  }
}

TEST_CASE("a misspelt subcommand, option, scene key or value gets a 'did you mean'") {
  const std::string d = test::temp_folder("did-you-mean");
  const std::string scene = std::string(SPLAT_SOURCE_DIR) + "/scenes/torus-checker.json";
  struct Case {
    std::string args, says;
  };
  const std::vector<Case> cases = {
      {"rendr " + scene, "rendr, did you mean 'render'?"},
      {"render " + scene + " --filtr ewa", "--filtr, did you mean '--filter'?"},
      {"render " + scene + " --set camera.widht=64 -o " + d + "/o.png",
       "unknown key \"widht\", did you mean 'width'?"},
      {"render " + scene + " --set render.visibility=fuzy -o " + d + "/o.png", "did you mean 'fuzzy'?"},
      {"render " + scene + " --filter ewa:cutof=2 -o " + d + "/o.png", "did you mean 'cutoff'?"},
      // A bad value an override put there blames the override, not the scene file.
      {"render " + scene + " --set camera.width=wide -o " + d + "/o.png",
       "splat: --set camera.width=wide: expected a whole number"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.args);
    const test::RunResult r = test::run_tool(c.args);
    CHECK(r.exit_code != 0);
    CHECK(count_lines(r.err) == 1);
    CHECK(r.err.find(c.says) != std::string::npos);
  }
}

TEST_CASE("splat points samples a scene's mesh into a cloud that reads back whole") {
  const std::string d = test::temp_folder("cli-points");
  const std::string scene = std::string(SPLAT_SOURCE_DIR) + "/scenes/bunny-text.json";
  const test::RunResult ok = test::run_tool("points " + scene + " -o " + d + "/bunny.ply");
  REQUIRE_MESSAGE(ok.exit_code == 0, ok.err);
  CHECK(ok.err.find("points: 34835 surfels from object 0") != std::string::npos);
  const PointCloud c = read_point_cloud(d + "/bunny.ply");
  CHECK(c.size() == 34835);
  // scenes/bunny-points.ply is this command's output, and stays so.
  CHECK(test::read_file(d + "/bunny.ply") ==
        test::read_file(std::string(SPLAT_SOURCE_DIR) + "/scenes/bunny-points.ply"));
  const test::RunResult bad = test::run_tool("points " + scene + " -o " + d + "/bunny.txt");
  CHECK(bad.exit_code == 2);
  CHECK(bad.err.find("does not end in .ply") != std::string::npos);
  const test::RunResult object = test::run_tool("points " + scene + " -o " + d + "/b.ply --object 3");
  CHECK(object.exit_code == 2);
  CHECK(object.err.find("has 1 object(s): 3 is not one") != std::string::npos);
  CHECK(!fs::exists(d + "/b.ply"));
}

TEST_CASE("a model whose UVs have no area (one vt for every corner) takes spherical ones, in both mappings") {
  // As an exporter's placeholder writes them: forward found no texel inside any face and drew
  // nothing, backward one texel's colour everywhere.
  const std::string d = test::temp_folder("cli-uv-area");
  std::ofstream(d + "/t.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 1\n"
                                 "f 1/1 3/1 2/1\nf 1/1 2/1 4/1\nf 1/1 4/1 3/1\nf 2/1 3/1 4/1\n";
  const std::string small = " --set camera.width=64 --set camera.height=48";
  for (const char* mapping : {"backward", "forward"}) {
    CAPTURE(std::string(mapping));
    const std::string out = d + "/" + mapping + ".png";
    const test::RunResult r =
        test::run_tool("render " + d + "/t.obj --mapping " + mapping + " -o " + out + small);
    CHECK(r.exit_code == 0);
    CHECK(r.err.find("t.obj: UVs without area (every face's at one point or on a line) and no materials: a "
                     "checker on spherical UVs") != std::string::npos);
    const Image img = read_image(out, ColorSpace::linear).image;
    size_t covered = 0;
    for (size_t i = 0; i < img.pixel_count(); ++i)
      covered += img.data()[i].r > 0.01f || img.data()[i].b > 0.01f;
    CHECK(covered > img.pixel_count() / 10);
  }
  // An OBJ with a library but no vt has no UVs (OpenMesh flagged the requested ones as read), and
  // a map_Kd that is not there is refused in its one line, before any note.
  std::ofstream(d + "/m.obj") << "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n";
  std::ofstream(d + "/m.mtl") << "newmtl a\nKd 0.5 0.5 0.5\nmap_Kd gone.png\n";
  CHECK(!load_mesh(d + "/m.obj").has_uvs());
  const test::RunResult gone = test::run_tool("render " + d + "/m.obj -o " + d + "/m.png");
  CHECK(gone.exit_code == 1);
  CHECK(gone.err == "splat: " + d + "/m.mtl:3: map_Kd file '" + d + "/gone.png' does not exist\n");
  // A scene that asks for the file's UVs is told why not.
  std::ofstream(d + "/s.json")
      << R"({"camera": {"eye": [2, 2, 2], "target": [0, 0, 0], "width": 64, "height": 48},
    "objects": [{"mesh": {"file": "t.obj"}, "texture": {"procedural": "checker"}}]})";
  const test::RunResult refused = test::run_tool("render " + d + "/s.json -o " + d + "/s.png");
  CHECK(refused.exit_code == 1);
  CHECK(refused.err.find("s.json:/objects/0/uv/source: the mesh's UVs have no area") != std::string::npos);
  CHECK(!fs::exists(d + "/s.png"));
}

TEST_CASE("a model file alone on the command line: render, scene, reference and study take it") {
  const std::string d = test::temp_folder("cli-model");
  // A tetrahedron with no UVs and no materials: splat's checker on spherical UVs, said on stderr.
  {
    std::ofstream obj(d + "/t.obj");
    obj << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  }
  const std::string small = " --set camera.width=64 --set camera.height=48";
  const test::RunResult r = test::run_tool("render " + d + "/t.obj -o " + d + "/a.png" + small);
  CHECK(r.exit_code == 0);
  CHECK(r.err.find("t.obj: no UVs and no materials: a checker on spherical UVs") != std::string::npos);
  fs::create_directories(d + "/scenes");
  REQUIRE(test::run_tool("scene " + d + "/t.obj -o " + d + "/scenes/t.json").exit_code == 0);
  const nlohmann::json scene = nlohmann::json::parse(test::read_file(d + "/scenes/t.json"));
  CHECK(scene["objects"][0]["mesh"]["file"] == "../t.obj");
  REQUIRE(test::run_tool("render " + d + "/scenes/t.json -o " + d + "/b.png" + small).exit_code == 0);
  // The same pixels (the files' provenance names their own sources).
  const Image a = read_image(d + "/a.png", ColorSpace::linear).image,
              b = read_image(d + "/b.png", ColorSpace::linear).image;
  REQUIRE(a.pixel_count() == b.pixel_count());
  CHECK(std::memcmp(a.data(), b.data(), a.pixel_count() * sizeof(Rgba)) == 0);
  size_t covered = 0;
  for (size_t i = 0; i < a.pixel_count(); ++i) covered += a.data()[i].r > 0.01f || a.data()[i].b > 0.01f;
  CHECK(covered > a.pixel_count() / 10);
  CHECK(test::run_tool("reference " + d + "/t.obj --spp 1 -o " + d + "/r.exr" + small).exit_code == 0);
  CHECK(test::run_tool("study boundary " + d + "/t.obj -o " + d + "/study" + small).exit_code == 0);
  CHECK(fs::exists(d + "/study/summary.json"));
  // Faces that name materials with no library to find them in, and no UVs (Assimp's box.obj):
  // the checker, and one line that says both (not a second line of "no materials" after "its
  // faces name materials").
  std::ofstream(d + "/box.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nusemtl red\nf 1 3 2\nf 1 2 4\n"
                                   "usemtl blue\nf 1 4 3\nf 2 3 4\n";
  const test::RunResult box = test::run_tool("render " + d + "/box.obj -o " + d + "/box.png" + small);
  CHECK(box.exit_code == 0);
  CHECK(count_lines(box.err) == 1);
  CHECK(box.err.find("box.obj: its faces name materials (usemtl) but it names no library (mtllib), and no "
                     "UVs: a checker on spherical UVs") != std::string::npos);
  CHECK(fs::exists(d + "/box.png"));
  // Not a model: a scene subcommand's refusal.
  CHECK(test::run_tool("scene " + d + "/a.png -o " + d + "/x.json").exit_code == 2);
  // Neither a scene nor a model: the formats splat reads, not "malformed JSON".
  std::ofstream(d + "/x.abc") << "not JSON";
  const test::RunResult other = test::run_tool("render " + d + "/x.abc -o " + d + "/h.png");
  CHECK(other.exit_code == 1);
  CHECK(count_lines(other.err) == 1);
  CHECK(other.err.find("x.abc: neither a scene (JSON) nor a model splat reads: OBJ, PLY") !=
        std::string::npos);
  CHECK(other.err.find("through Assimp 3d 3ds 3mf ac") != std::string::npos);
  CHECK(other.err.find(" obj ") == std::string::npos);  // the own readers' are not listed again
  CHECK(!fs::exists(d + "/h.png"));
  // A format Assimp reads, broken: Assimp's own reason, in one line.
  std::ofstream(d + "/horse.3ds") << "MM\x01\x02 not JSON";
  const test::RunResult broken = test::run_tool("render " + d + "/horse.3ds -o " + d + "/h.png");
  CHECK(broken.exit_code == 1);
  CHECK(count_lines(broken.err) == 1);
  CHECK(broken.err.find("horse.3ds: 3DS file is either empty or corrupt") != std::string::npos);
  CHECK(!fs::exists(d + "/h.png"));
}

TEST_CASE("a Gaussian scene's filter is --gaussian-filter, a mesh's --filter: a name means one filter") {
  const std::string d = test::temp_folder("cli-gaussian-filter");
  const std::string g = std::string(SPLAT_SOURCE_DIR) + "/scenes/bunny-gaussians.json",
                    m = std::string(SPLAT_SOURCE_DIR) + "/scenes/plane-checker.json",
                    small = " --set camera.width=64 --set camera.height=48 --quiet";
  const test::RunResult mip = test::run_tool("render " + g + " --gaussian-filter mip -o " + d +
                                             "/mip.png --stats-json " + d + "/s.json" + small);
  REQUIRE_MESSAGE(mip.exit_code == 0, mip.err);
  CHECK(nlohmann::json::parse(test::read_file(d + "/s.json"))["filter"] == "mip:variance=0.1");
  // `ewa` names two filters, the texture kernel and the Gaussians' low-pass: each option takes its own.
  const test::RunResult texture = test::run_tool("render " + g + " --filter ewa -o " + d + "/a.png" + small);
  CHECK(texture.exit_code == 2);
  CHECK(count_lines(texture.err) == 1);
  CHECK(texture.err.find(
            "--filter: a Gaussian scene's filter is --gaussian-filter (dilate, compensated, mip") !=
        std::string::npos);
  const test::RunResult mesh =
      test::run_tool("render " + m + " --gaussian-filter ewa -o " + d + "/b.png" + small);
  CHECK(mesh.exit_code == 2);
  CHECK(mesh.err.find("--gaussian-filter: is for Gaussian splat scenes") != std::string::npos);
  CHECK(!fs::exists(d + "/a.png"));
  CHECK(!fs::exists(d + "/b.png"));
}

TEST_CASE(
    "a Gaussian splat capture alone on the command line: framed, or seen from its cameras.json's camera 0") {
  // 3DGS's output layout: MODEL/point_cloud/iteration_30000/point_cloud.ply beside MODEL/cameras.json.
  const std::string d = test::temp_folder("cli-capture");
  const std::string ply = d + "/model/point_cloud/iteration_30000/point_cloud.ply";
  fs::create_directories(fs::path(ply).parent_path());
  // Camera 0 at (1, 2, -3) looking at the origin, COLMAP's axes (x right, y down, z forward) as
  // the columns of its camera-to-world rotation; one small white Gaussian at camera coordinates
  // (0.5, 0.3, 4), which a pinhole of fx = fy = 180 puts at pixel (180 0.5 / 4 + 100,
  // 180 0.3 / 4 + 75) = (122.5, 88.5) of a 200 x 150 image: pixel (122, 88)'s centre.
  const Vec3 eye(1, 2, -3), z = -eye.normalized(), x = Vec3(0, 1, 0).cross(z).normalized(), y = z.cross(x);
  GaussianCloud g;
  const Vec3 p = eye + 4 * z + 0.5 * x + 0.3 * y;
  g.position = {p.cast<float>()};
  g.scale = {Vec3f(0.01f, 0.01f, 0.01f)};
  g.rotation = {Eigen::Vector4f(1, 0, 0, 0)};
  g.opacity = {0.99f};
  g.sh = {1.7725f, 1.7725f, 1.7725f};  // (1 - 0.5) / Y00: white
  write_gaussians_ply(ply, g);
  // Framed without cameras: the capture is in view.
  const test::RunResult framed = test::run_tool("render " + ply + " -o " + d + "/framed.png");
  REQUIRE_MESSAGE(framed.exit_code == 0, framed.err);
  CHECK(framed.err.find("no cameras.json beside it or two folders up") != std::string::npos);
  nlohmann::json camera0 = {
      {"id", 0},
      {"img_name", "00000"},
      {"width", 200},
      {"height", 150},
      {"position", {eye.x(), eye.y(), eye.z()}},
      {"rotation", {{x.x(), y.x(), z.x()}, {x.y(), y.y(), z.y()}, {x.z(), y.z(), z.z()}}},
      {"fx", 180.0},
      {"fy", 180.0}};
  std::ofstream(d + "/model/cameras.json") << nlohmann::json::array({camera0}).dump();
  const test::RunResult seen = test::run_tool("render " + ply + " -o " + d + "/seen.png");
  REQUIRE_MESSAGE(seen.exit_code == 0, seen.err);
  CHECK(seen.err.find("camera 0 of ") != std::string::npos);
  CHECK(seen.err.find("(1 cameras, 00000; --set camera.index=N for another)") != std::string::npos);
  const Image img = read_image(d + "/seen.png", ColorSpace::linear).image;
  REQUIRE(img.width() == 200);
  REQUIRE(img.height() == 150);
  int bx = -1, by = -1;
  float best = -1;
  for (int py = 0; py < 150; ++py)
    for (int px = 0; px < 200; ++px)
      if (img.at(px, py).r > best) best = img.at(px, py).r, bx = px, by = py;
  CHECK(best > 0.5f);
  CHECK(bx == 122);
  CHECK(by == 88);
  // The scene it makes, written elsewhere, names both files from there and renders the same.
  REQUIRE(test::run_tool("scene " + ply + " -o " + d + "/capture.json").exit_code == 0);
  const nlohmann::json s = nlohmann::json::parse(test::read_file(d + "/capture.json"));
  CHECK(s["camera"] == nlohmann::json{{"from", "model/cameras.json"}, {"index", 0}});
  CHECK(s["objects"][0]["gaussians"]["file"] == "model/point_cloud/iteration_30000/point_cloud.ply");
  REQUIRE(test::run_tool("render " + d + "/capture.json -o " + d + "/scene.png").exit_code == 0);
  const Image again = read_image(d + "/scene.png", ColorSpace::linear).image;
  CHECK(std::memcmp(again.data(), img.data(), img.pixel_count() * sizeof(Rgba)) == 0);
  const CameraSpec spec = load_scene(d + "/capture.json").camera;
  CHECK(spec.near == 0.2);
  CHECK(spec.fov_y_deg == doctest::Approx(2 * std::atan(75.0 / 180) * 180 / M_PI));
  // Another training view by its index or its image's name; one that does not exist is refused.
  camera0["img_name"] = "00001";
  camera0["position"] = {eye.x(), eye.y(), eye.z() - 1};
  nlohmann::json two = nlohmann::json::array({camera0, camera0});
  two[0]["img_name"] = "00000";
  two[0]["position"] = {eye.x(), eye.y(), eye.z()};
  std::ofstream(d + "/model/cameras.json") << two.dump();
  CHECK(load_scene(d + "/capture.json", {"camera.index=1"}).camera.eye.z() == doctest::Approx(eye.z() - 1));
  CHECK(load_scene(d + "/capture.json", {"camera.name=\"00001\"", "camera.index=0"}).camera.eye.z() ==
        doctest::Approx(eye.z() - 1));
  const test::RunResult missing =
      test::run_tool("render " + d + "/capture.json --set camera.index=5 -o " + d + "/m.png");
  CHECK(missing.exit_code == 1);
  CHECK(missing.err.find("cameras.json: camera 5 does not exist (2 cameras)") != std::string::npos);
  // --camera-index N is --set camera.index=N: the same bytes, and the model file as the scene too.
  REQUIRE(
      test::run_tool("render " + d + "/capture.json --set camera.index=1 -o " + d + "/i1.png").exit_code ==
      0);
  REQUIRE(test::run_tool("render " + d + "/capture.json --camera-index 1 -o " + d + "/c1.png").exit_code ==
          0);
  REQUIRE(test::run_tool("render " + ply + " --camera-index 1 -o " + d + "/p1.png").exit_code == 0);
  const Image i1 = read_image(d + "/i1.png", ColorSpace::linear).image,
              c1 = read_image(d + "/c1.png", ColorSpace::linear).image,
              p1 = read_image(d + "/p1.png", ColorSpace::linear).image;
  CHECK(std::memcmp(i1.data(), c1.data(), i1.pixel_count() * sizeof(Rgba)) == 0);
  CHECK(std::memcmp(i1.data(), p1.data(), i1.pixel_count() * sizeof(Rgba)) == 0);
  CHECK(std::memcmp(i1.data(), img.data(), img.pixel_count() * sizeof(Rgba)) != 0);  // another view
  // A camera of its own (eye, target) has no index to choose by.
  const test::RunResult no_from =
      test::run_tool("render " + std::string(SPLAT_SOURCE_DIR) +
                     "/scenes/bunny-text.json --camera-index 1 -o " + d + "/n.png");
  CHECK(no_from.exit_code == 1);
  CHECK(no_from.err.find("camera.index=1: a camera chosen by index needs camera.from") != std::string::npos);
  CHECK(!fs::exists(d + "/n.png"));
  // A cameras.json that is not 3DGS's is refused by name.
  std::ofstream(d + "/model/cameras.json") << R"([{"id": 0, "fx": 180}])";
  const test::RunResult bad = test::run_tool("render " + ply + " -o " + d + "/bad.png");
  CHECK(bad.exit_code == 1);
  CHECK(bad.err.find("cameras.json: camera 0: a 3DGS camera has 'position'") != std::string::npos);
  CHECK(!fs::exists(d + "/bad.png"));
}

TEST_SUITE_END();
