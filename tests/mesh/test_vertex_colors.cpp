/// Vertex colours: OBJ `v x y z r g b`, PLY red green blue (display values, decoded from sRGB) and
/// glTF COLOR_0 (linear), interpolated across faces and multiplied into the texture's colour, in
/// both mappings and the reference; a mesh of colours alone renders them with no texture.

#include <doctest/doctest.h>

#include <cstring>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/image/color.hpp"
#include "helpers.hpp"
#include "mesh/io/gltf.hpp"
#include "mesh/io/load.hpp"
#include "splat/reference/reference.hpp"
#include "splat/render/render_scene.hpp"
#include "splat/scene/model_scene.hpp"
#include "splat/scene/scene.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

namespace {

// A unit quad in the x-y plane facing +z, seen square on, filling the middle of a 48 x 48 view.
std::string scene_of(const std::string& mesh_json, const std::string& extra = "") {
  return fmt::format(R"({{
    "camera": {{"eye": [0.5, 0.5, 2.0], "target": [0.5, 0.5, 0], "fov_y_deg": 40, "width": 48, "height": 48}},
    "shading": {{"model": "none"}},
    "objects": [{{"mesh": {}{}}}]}})",
                     mesh_json, extra);
}

Rgba centre(const Scene& s, int which) {
  SceneRenderOptions o;
  o.quiet = true;
  if (which == 2) {
    ReferenceOptions r;
    r.spp = 2;
    r.quiet = true;
    return render_reference(s, r).color.at(24, 24);
  }
  return render_scene(s, which ? Mapping::forward : Mapping::backward, o).color.at(24, 24);
}

}  // namespace

TEST_CASE(
    "vertex colours of an OBJ, a PLY and a glTF render with no texture, in both mappings and the reference") {
  const std::string d = test::temp_folder("vertex-colors");
  // The quad's four corners all of one colour, so its middle reads that colour whatever the
  // interpolation: the OBJ's red, the PLY's green (bytes), the glTF's blue (linear floats).
  std::ofstream(d + "/q.obj")
      << "v 0 0 0 0.5 0 0\nv 1 0 0 0.5 0 0\nv 1 1 0 0.5 0 0\nv 0 1 0 0.5 0 0\nf 1 2 3\nf 1 3 4\n";
  std::ofstream(d + "/q.ply")
      << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
         "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
         "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
         "0 0 0 0 128 0\n1 0 0 0 128 0\n1 1 0 0 128 0\n0 1 0 0 128 0\n3 0 1 2\n3 0 2 3\n";
  std::string bin;
  const std::vector<float> pos = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0},
                           col = {0, 0, 0.25f, 0, 0, 0.25f, 0, 0, 0.25f, 0, 0, 0.25f};
  const std::vector<uint16_t> idx = {0, 1, 2, 0, 2, 3};
  bin.append(reinterpret_cast<const char*>(pos.data()), 48);
  bin.append(reinterpret_cast<const char*>(col.data()), 48);
  bin.append(reinterpret_cast<const char*>(idx.data()), 12);
  std::ofstream(d + "/q.bin", std::ios::binary) << bin;
  const nlohmann::json g = {
      {"asset", {{"version", "2.0"}}},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}, {"COLOR_0", 1}}}, {"indices", 2}}}}}}},
      {"accessors",
       {{{"bufferView", 0},
         {"componentType", 5126},
         {"count", 4},
         {"type", "VEC3"},
         {"min", {0, 0, 0}},
         {"max", {1, 1, 0}}},
        {{"bufferView", 1}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}},
        {{"bufferView", 2}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}}}},
      {"bufferViews",
       {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 48}},
        {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 48}},
        {{"buffer", 0}, {"byteOffset", 96}, {"byteLength", 12}}}},
      {"buffers", {{{"byteLength", 108}, {"uri", "q.bin"}}}}};
  std::ofstream(d + "/q.gltf") << g.dump();
  REQUIRE(load_mesh(d + "/q.obj").has_colors());
  REQUIRE(load_mesh(d + "/q.ply").has_colors());
  REQUIRE(load_gltf(d + "/q.gltf")[0].mesh.has_colors());
  // Alone (splat render q.obj), a model of colours renders them, not a checker.
  const nlohmann::json alone = model_scene_json(d + "/q.obj", false);
  CHECK(!alone["objects"][0].contains("texture"));
  CHECK(!alone["objects"][0].contains("uv"));
  const float red = srgb_to_linear(0.5f), green = srgb_to_linear(128 / 255.0f);
  struct Case {
    const char* file;
    Rgba expected;
  };
  for (const Case& c :
       {Case{"q.obj", {red, 0, 0, 1}}, Case{"q.ply", {0, green, 0, 1}}, Case{"q.gltf", {0, 0, 0.25f, 1}}}) {
    CAPTURE(c.file);
    const Scene s = parse_scene_text(scene_of(fmt::format(R"({{"file": "{}"}})", c.file)), d + "/s.json");
    for (int which : {0, 1, 2}) {
      CAPTURE(which);  // backward, forward, reference
      const Rgba p = centre(s, which);
      CHECK(p.r == doctest::Approx(c.expected.r).epsilon(0.01));
      CHECK(p.g == doctest::Approx(c.expected.g).epsilon(0.01));
      CHECK(p.b == doctest::Approx(c.expected.b).epsilon(0.01));
    }
  }
}

TEST_CASE("vertex colours are interpolated across a face and multiply the texture") {
  const std::string d = test::temp_folder("vertex-colors-texture");
  // Black along x = 0, white along x = 1, with UVs: the middle column reads half the texture's
  // value (linear), the left edge nearly black.
  std::ofstream(d + "/q.obj") << "v 0 0 0 0 0 0\nv 1 0 0 1 1 1\nv 1 1 0 1 1 1\nv 0 1 0 0 0 0\n"
                                 "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n";
  const std::string texture = R"(, "texture": {"procedural": "constant", "color": [0.8, 0.4, 0.2]})";
  const Scene s = parse_scene_text(scene_of(R"({"file": "q.obj"})", texture), d + "/s.json");
  SceneRenderOptions o;
  o.quiet = true;
  for (const Mapping m : {Mapping::backward, Mapping::forward}) {
    CAPTURE(to_string(m));
    const SceneRender r = render_scene(s, m, o);
    const Rgba mid = r.color.at(24, 24);
    CHECK(mid.r == doctest::Approx(0.4).epsilon(0.05));  // 0.8 x 1/2 at the quad's middle
    CHECK(mid.g == doctest::Approx(0.2).epsilon(0.05));
    CHECK(r.color.at(14, 24).r < 0.2f);  // towards the black edge
    CHECK(r.color.at(34, 24).r > 0.6f);  // towards the white one
  }
}

TEST_SUITE_END();
