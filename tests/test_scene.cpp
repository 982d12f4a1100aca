/// Scene files and `splat render`: located errors, overrides, the shipped scenes, determinism.

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "error.hpp"
#include "helpers.hpp"
#include "image_io.hpp"
#include "scene.hpp"

using namespace splat;
namespace fs = std::filesystem;

namespace {

const char* kGood = R"({
  "camera": {"eye": [0, 0.5, 3], "target": [0, 0, 0], "width": 48, "height": 40},
  "objects": [{"mesh": {"shape": "sphere"}, "texture": {"procedural": "checker", "size": [64, 64]}}]
})";

std::string scene_error(const std::string& json) {
  try {
    parse_scene(nlohmann::json::parse(json), "s.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("bad scene values are errors naming the file and the JSON pointer") {
  auto with = [](const std::string& from, const std::string& to) {
    std::string s = kGood;
    const size_t at = s.find(from);
    REQUIRE(at != std::string::npos);
    return s.replace(at, from.size(), to);
  };
  CHECK(scene_error(kGood) == "no error");
  CHECK(scene_error(with("\"width\": 48", "\"widht\": 48")) == "s.json:/camera/widht: unknown key \"widht\"");
  CHECK(scene_error(with("\"width\": 48", "\"width\": \"big\"")) ==
        "s.json:/camera/width: expected a whole number, got \"big\"");
  CHECK(scene_error(with("{\"shape\": \"sphere\"}",
                         "{\"shape\": \"sphere\"}, \"uv\": {\"source\": \"sphereical\"}")) ==
        "s.json:/objects/0/uv/source: unknown value \"sphereical\" (file, planar, spherical, cylindrical)");
  CHECK(scene_error(with("\"target\": [0, 0, 0]", "\"target\": [0, 0.5, 3]")) ==
        "s.json:/camera: camera eye and target coincide");
  CHECK(scene_error(with("\"objects\": [", "\"objects\": [], \"x\": [")).find("s.json:/objects") == 0);
  CHECK(scene_error(with("{\"shape\": \"sphere\"}", "{}")) ==
        "s.json:/objects/0/mesh: give exactly one of \"file\" and \"shape\"");
  CHECK(scene_error(R"({"objects": []})") == "s.json:/objects: a scene needs at least one object");
  CHECK(scene_error(R"({"camera": {"fov_y_deg": 180}, "objects": [{}]})") ==
        "s.json:/camera: camera fov_y_deg must be in (0, 180)");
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

TEST_CASE("--set overrides one value by its dotted path, parsed as JSON") {
  nlohmann::json j = nlohmann::json::parse(kGood);
  apply_override(j, "camera.width=96");
  apply_override(j, "objects.0.texture.size=[32,16]");
  apply_override(j, "objects.0.texture.procedural=zoneplate");
  CHECK(j["camera"]["width"] == 96);
  CHECK(j["objects"][0]["texture"]["size"] == nlohmann::json::array({32, 16}));
  CHECK(j["objects"][0]["texture"]["procedural"] == "zoneplate");
  CHECK_THROWS_AS(apply_override(j, "camera"), UsageError);
  CHECK_THROWS_AS(apply_override(j, "lights.0.color=1"), UsageError);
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
    CHECK(slurp(base + "-1.exr") == slurp(base + "-2.exr"));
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
  CHECK(rendered == 7);
}
