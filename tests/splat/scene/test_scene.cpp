/// Scene files and `splat render`: located errors, overrides, the shipped scenes, determinism.

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/base/error.hpp"
#include "core/image/image_io.hpp"
#include "helpers.hpp"
#include "splat/scene/scene.hpp"

using namespace splat;
namespace fs = std::filesystem;

TEST_SUITE_BEGIN("unit");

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
        "s.json:/objects/0/uv/source: unknown value \"sphereical\" (file, planar, spherical, cylindrical), "
        "did you mean 'spherical'?");
  CHECK(scene_error(with("\"target\": [0, 0, 0]", "\"target\": [0, 0.5, 3]")) ==
        "s.json:/camera: camera eye and target coincide");
  CHECK(scene_error(with("\"objects\": [", "\"objects\": [], \"x\": [")).find("s.json:/objects") == 0);
  CHECK(scene_error(with("{\"shape\": \"sphere\"}", "{}")) ==
        "s.json:/objects/0/mesh: give exactly one of \"file\" and \"shape\"");
  CHECK(scene_error(R"({"objects": []})") == "s.json:/objects: a scene needs at least one object");
  CHECK(scene_error(R"({"camera": {"fov_y_deg": 180}, "objects": [{}]})") ==
        "s.json:/camera: camera fov_y_deg must be in (0, 180)");
  const std::string texture = "\"texture\": {\"procedural\": \"checker\", \"size\": [64, 64]}";
  CHECK(scene_error(with(texture, texture + ", \"address\": [\"mirror\", \"clamp\"]")) == "no error");
  CHECK(scene_error(with(texture, texture + ", \"address\": \"mirror\"")) == "no error");
  CHECK(scene_error(with(texture, texture + ", \"address\": [\"mirror\"]")) ==
        "s.json:/objects/0/address: [s, t]: two address modes, not 1");
  CHECK(scene_error(with(texture, texture + ", \"address\": [\"wrap\", \"mirrored\"]")) ==
        "s.json:/objects/0/address/1: \"mirrored\" is not an address mode (border, clamp, wrap, mirror)");
  const Scene both = parse_scene(
      nlohmann::json::parse(with(texture, texture + ", \"address\": [\"mirror\", \"clamp\"]")), "s.json");
  CHECK(both.objects[0].address == Addressing(Address::mirror, Address::clamp));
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

TEST_SUITE_END();
