#include "splat/scene/model_scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <sstream>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "mesh/gltf.hpp"
#include "mesh/load.hpp"
#include "mesh/point_cloud.hpp"

namespace splat {

namespace {

std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), ::tolower);
  return e;
}

// A PLY of no faces (no face element, or one of count 0) is a point cloud.
bool ply_has_faces(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  for (int n = 0; std::getline(in, line) && n < 100000; ++n) {
    if (line.rfind("end_header", 0) == 0) break;
    std::istringstream words(line);
    std::string key, name;
    long long count = 0;
    if (words >> key >> name >> count && key == "element" && name == "face" && count > 0) return true;
  }
  return false;
}

struct Bounds {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  void add(const Vec3& p) { lo = lo.cwiseMin(p), hi = hi.cwiseMax(p); }
};

// The camera of the default field of view (40 degrees, 512 x 512) at a three-quarter view of the
// bounds (azimuth 45 degrees, elevation 30, y up): the bounding sphere fits the view's height
// with 5% to spare.
nlohmann::json framing_camera(const Bounds& b, const std::string& path) {
  const Vec3 centre = (b.lo + b.hi) / 2;
  const double radius = (b.hi - b.lo).norm() / 2;
  if (!std::isfinite(radius) || !(radius > 0))
    input_error(path, "its points span no volume: nothing to frame (write a scene with a camera)");
  const double fov = 40, elevation = 30 * std::numbers::pi / 180, azimuth = 45 * std::numbers::pi / 180;
  const Vec3 dir(std::cos(elevation) * std::sin(azimuth), std::sin(elevation),
                 std::cos(elevation) * std::cos(azimuth));
  const double distance = 1.05 * radius / std::sin(fov / 2 * std::numbers::pi / 180);
  const Vec3 eye = centre + distance * dir;
  return {{"eye", {eye.x(), eye.y(), eye.z()}},
          {"target", {centre.x(), centre.y(), centre.z()}},
          {"up", {0, 1, 0}},
          {"fov_y_deg", fov},
          {"near", distance / 100}};
}

}  // namespace

bool is_model_file(const std::string& path) {
  const std::string e = lower_extension(path);
  for (const char* m : {".obj", ".ply", ".off", ".stl", ".stla", ".stlb", ".om", ".gltf", ".glb", ".xyz"})
    if (e == m) return true;
  return false;
}

nlohmann::json model_scene_json(const std::string& path, bool say) {
  require_readable_file(path);
  const std::string name = std::filesystem::path(path).filename().string();
  const std::string e = lower_extension(path);
  Bounds bounds;
  nlohmann::json object;
  nlohmann::json scene;
  auto note = [&](const std::string& what) {
    if (say) std::cerr << fmt::format("splat: {}: {}\n", path, what);
  };
  if (e == ".xyz" || (e == ".ply" && !ply_has_faces(path))) {
    // A cloud: its surfels are splatted, by forward mapping only.
    for (const Vec3& p : read_point_cloud(path).position) bounds.add(p);
    object = {{"points", {{"file", name}}}};
    scene["render"] = {{"mapping", "forward"}};
  } else if (is_gltf_file(path)) {
    bool uvs = true;
    for (const GltfPart& part : load_gltf(path)) {
      for (const Vec3& p : part.mesh.positions) bounds.add(p);
      uvs = uvs && part.mesh.has_uvs();
    }
    object = {{"mesh", {{"file", name}}}};
    if (!uvs) {  // its materials' factors need none, a texture would: spherical ones
      object["uv"] = {{"source", "spherical"}};
      note("a primitive without TEXCOORD_0: its materials on spherical UVs");
    }
  } else {
    const TriangleMesh mesh = load_mesh(path);
    for (const std::array<int, 3>& f : mesh.faces)
      for (int k = 0; k < 3; ++k) bounds.add(mesh.positions[f[k]]);
    object = {{"mesh", {{"file", name}}}};
    const bool materials = !mesh.materials.empty() || !mesh.texture_file.empty();
    if (!materials && mesh.has_colors()) {  // its vertex colours alone (build_objects)
      scene["camera"] = framing_camera(bounds, path);
      scene["objects"] = nlohmann::json::array({object});
      return scene;
    }
    if (!mesh.has_uvs()) object["uv"] = {{"source", "spherical"}};
    // 16 squares a side, light grey and slate blue: both stand apart from the black background.
    if (!materials)
      object["texture"] = {
          {"procedural", "checker"}, {"checks", 16}, {"a", {0.8, 0.8, 0.8}}, {"b", {0.15, 0.2, 0.4}}};
    if (!mesh.has_uvs() && !materials)
      note("no UVs and no materials: a checker on spherical UVs");
    else if (!mesh.has_uvs())
      note("no UVs: its materials on spherical UVs");
    else if (!materials)
      note("no materials: a checker on its UVs");
  }
  if (is_gltf_file(path) && gltf_camera_count(path) > 0) {
    scene["camera"] = {{"from", name}, {"index", 0}};  // the file's own first camera
    note("its first camera");
  } else {
    scene["camera"] = framing_camera(bounds, path);
  }
  scene["objects"] = nlohmann::json::array({object});
  return scene;
}

}  // namespace splat
