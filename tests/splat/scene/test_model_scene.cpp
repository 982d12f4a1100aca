/// A model file rendered with no scene (`splat render model.obj`): every model format framed by the
/// camera of model_scene_json, a checker where the model has no UVs or materials, and the scene
/// `splat scene` writes giving the same pixels.

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "helpers.hpp"
#include "mesh/io/load.hpp"
#include "mesh/shape/shapes.hpp"
#include "splat/render/render_scene.hpp"
#include "splat/scene/model_scene.hpp"
#include "splat/scene/scene.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

namespace {

// A torus with its major axis tilted, moved off the origin and scaled, so the framing has work to do.
TriangleMesh model() {
  TriangleMesh m = std::move(*shape_registry().create("torus:segments=[48,16]", "test"));
  for (Vec3& p : m.positions) p = Vec3(30 * p.x() + 100, 30 * p.z() - 5, -30 * p.y() + 40);
  return m;
}

void write_obj(const std::string& path, const TriangleMesh& m) {
  std::ofstream out(path);
  for (const Vec3& p : m.positions) out << fmt::format("v {} {} {}\n", p.x(), p.y(), p.z());
  for (const auto& f : m.faces) out << fmt::format("f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1);
}

void write_ply(const std::string& path, const TriangleMesh& m) {
  std::ofstream out(path);
  out << fmt::format(
      "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\n"
      "property float z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
      m.positions.size(), m.faces.size());
  for (const Vec3& p : m.positions) out << fmt::format("{} {} {}\n", p.x(), p.y(), p.z());
  for (const auto& f : m.faces) out << fmt::format("3 {} {} {}\n", f[0], f[1], f[2]);
}

void write_stl(const std::string& path, const TriangleMesh& m) {
  std::ofstream out(path);
  out << "solid t\n";
  for (const auto& f : m.faces) {
    out << "facet normal 0 0 0\nouter loop\n";
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = m.positions[f[k]];
      out << fmt::format("vertex {} {} {}\n", p.x(), p.y(), p.z());
    }
    out << "endloop\nendfacet\n";
  }
  out << "endsolid t\n";
}

void write_gltf(const std::string& path, const TriangleMesh& m) {
  std::string bin;
  for (const Vec3& p : m.positions)
    for (int c = 0; c < 3; ++c) {
      const float v = static_cast<float>(p[c]);
      bin.append(reinterpret_cast<const char*>(&v), 4);
    }
  const size_t positions = bin.size();
  for (const auto& f : m.faces)
    for (int k = 0; k < 3; ++k) {
      const uint32_t i = static_cast<uint32_t>(f[k]);
      bin.append(reinterpret_cast<const char*>(&i), 4);
    }
  std::ofstream(path + ".bin", std::ios::binary) << bin;
  Vec3 lo = m.positions[0], hi = lo;
  for (const Vec3& p : m.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const nlohmann::json g = {
      {"asset", {{"version", "2.0"}}},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}}}}}},
      {"accessors",
       {{{"bufferView", 0},
         {"componentType", 5126},
         {"count", m.positions.size()},
         {"type", "VEC3"},
         {"min", {lo.x(), lo.y(), lo.z()}},
         {"max", {hi.x(), hi.y(), hi.z()}}},
        {{"bufferView", 1}, {"componentType", 5125}, {"count", 3 * m.faces.size()}, {"type", "SCALAR"}}}},
      {"bufferViews",
       {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", positions}},
        {{"buffer", 0}, {"byteOffset", positions}, {"byteLength", bin.size() - positions}}}},
      {"buffers",
       {{{"byteLength", bin.size()}, {"uri", std::filesystem::path(path).filename().string() + ".bin"}}}},
      {"materials", nlohmann::json::array()}};
  std::ofstream(path) << g.dump();
}

double covered_share(const SceneRender& r) {
  size_t covered = 0;
  for (size_t i = 0; i < r.color.pixel_count(); ++i) covered += r.color.data()[i].a > 0;
  return double(covered) / r.color.pixel_count();
}

}  // namespace

TEST_CASE("an OBJ, a PLY, an STL and a glTF with no scene are each framed by the camera, in both mappings") {
  const std::string d = test::temp_folder("model-scene");
  const TriangleMesh m = model();
  write_obj(d + "/t.obj", m), write_ply(d + "/t.ply", m), write_stl(d + "/t.stl", m),
      write_gltf(d + "/t.gltf", m);
  for (const char* file : {"/t.obj", "/t.ply", "/t.stl", "/t.gltf"}) {
    CAPTURE(file);
    REQUIRE(is_model_file(d + file));
    const Scene s = load_scene(d + file, {"camera.width=128", "camera.height=128"});
    SceneRenderOptions o;
    o.quiet = true;
    for (const Mapping mapping : {Mapping::backward, Mapping::forward}) {
      const double share = covered_share(render_scene(s, mapping, o));
      INFO("covered " << share);
      CHECK(share > 0.10);
      CHECK(share < 0.70);
    }
  }
  // The glTF's factor-less material is its default white; the others get the checker.
  const nlohmann::json obj = model_scene_json(d + "/t.obj", false);
  CHECK(obj["objects"][0]["uv"]["source"] == "spherical");
  CHECK(obj["objects"][0]["texture"]["procedural"] == "checker");
  CHECK(obj["camera"]["fov_y_deg"] == 40.0);
  // Not models: a scene file, an image.
  CHECK(!is_model_file(d + "/t.json"));
  CHECK(!is_model_file(d + "/t.png"));
}

TEST_CASE("a model's scene written elsewhere (splat scene) renders the same pixels as the model alone") {
  const std::string d = test::temp_folder("model-scene-copy");
  write_obj(d + "/t.obj", model());
  std::filesystem::create_directories(d + "/scenes");
  nlohmann::json scene = model_scene_json(d + "/t.obj", false);
  scene["objects"][0]["mesh"]["file"] = "../t.obj";  // as `splat scene` writes it, against its own folder
  std::ofstream(d + "/scenes/t.json") << scene.dump(2);
  SceneRenderOptions o;
  o.quiet = true;
  const std::vector<std::string> small = {"camera.width=96", "camera.height=64"};
  const SceneRender a = render_scene(load_scene(d + "/t.obj", small), Mapping::forward, o);
  const SceneRender b = render_scene(load_scene(d + "/scenes/t.json", small), Mapping::forward, o);
  REQUIRE(a.color.pixel_count() == b.color.pixel_count());
  CHECK(std::memcmp(a.color.data(), b.color.data(), a.color.pixel_count() * sizeof(Rgba)) == 0);
  CHECK(covered_share(a) > 0.05);
}

TEST_CASE("a point-cloud model renders forward, and a model of no extent is refused with its name") {
  const std::string d = test::temp_folder("model-scene-points");
  std::ofstream(d + "/c.xyz") << "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0.5 0.5 0.1\n";
  const nlohmann::json c = model_scene_json(d + "/c.xyz", false);
  CHECK(c["objects"][0].contains("points"));
  CHECK(c["render"]["mapping"] == "forward");
  std::ofstream(d + "/flat.obj") << "v 1 1 1\nv 1 1 1\nv 1 1 1\nf 1 2 3\n";
  CHECK_THROWS_AS(model_scene_json(d + "/flat.obj", false), InputError);
}

TEST_CASE("a closed mesh wound inside out renders forward as it does wound outwards") {
  // The torus with its UVs, once as made (outwards) and once with every face's winding turned.
  const std::string d = test::temp_folder("model-scene-inward");
  const TriangleMesh m = std::move(*shape_registry().create("torus:segments=[48,16]", "test"));
  for (const bool inward : {false, true}) {
    std::ofstream out(d + (inward ? "/in.obj" : "/out.obj"));
    for (const Vec3& p : m.positions) out << fmt::format("v {} {} {}\n", p.x(), p.y(), p.z());
    for (size_t f = 0; f < m.face_count(); ++f)
      for (int k = 0; k < 3; ++k) out << fmt::format("vt {} {}\n", m.uvs[f][k].x(), m.uvs[f][k].y());
    for (size_t f = 0; f < m.face_count(); ++f) {
      const int a = static_cast<int>(3 * f) + 1;
      const auto& v = m.faces[f];
      if (inward)
        out << fmt::format("f {}/{} {}/{} {}/{}\n", v[0] + 1, a, v[2] + 1, a + 2, v[1] + 1, a + 1);
      else
        out << fmt::format("f {}/{} {}/{} {}/{}\n", v[0] + 1, a, v[1] + 1, a + 1, v[2] + 1, a + 2);
    }
  }
  CHECK(!inward_wound(load_mesh(d + "/out.obj")));
  CHECK(inward_wound(load_mesh(d + "/in.obj")));
  auto scene = [&](const char* file) {
    return parse_scene_text(
        fmt::format(R"({{"camera": {{"eye": [0, 2.0, 2.4], "target": [0, 0, 0], "width": 96,
        "height": 96}}, "shading": {{"model": "none"}}, "objects": [{{"mesh": {{"file": "{}"}},
        "texture": {{"procedural": "checker", "size": [128, 128]}}}}]}})",
                    file),
        d + "/s.json");
  };
  SceneRenderOptions o;
  o.quiet = true;
  const SceneRender out = render_scene(scene("out.obj"), Mapping::forward, o);
  const SceneRender in = render_scene(scene("in.obj"), Mapping::forward, o);
  double differ = 0;
  size_t covered = 0;
  for (size_t i = 0; i < out.color.pixel_count(); ++i) {
    differ += std::abs(out.color.data()[i].r - in.color.data()[i].r);
    covered += in.color.data()[i].a > 0;
  }
  differ /= out.color.pixel_count();
  INFO("mean |outward - inward| " << differ);
  CHECK(differ < 0.002);  // the same surface seen: culling by the winding kept the inside before
  CHECK(covered > out.color.pixel_count() / 5);
}

TEST_SUITE_END();
