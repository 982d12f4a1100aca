#include "splat/scene/model_scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <numbers>
#include <sstream>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "mesh/io/capture_cameras.hpp"
#include "mesh/io/gaussian_cloud.hpp"
#include "mesh/io/load.hpp"
#include "mesh/io/materials.hpp"
#include "mesh/io/model_parts.hpp"
#include "mesh/io/ply_file.hpp"
#include "mesh/io/point_cloud.hpp"

namespace splat {

namespace {

// What a PLY's header says it holds: faces (a mesh; no face element, or one of count 0, is a
// point cloud), and whether its vertices carry 3DGS's properties (a Gaussian splat capture).
struct PlyKind {
  bool faces = false, gaussians = false;
};
PlyKind ply_kind(const std::string& path) {
  const PlyFile file = read_ply_header(path, "model");
  PlyKind k;
  const PlyElement* face = file.find("face");
  k.faces = face && face->count > 0;
  const PlyElement* v = file.find("vertex");
  // 3DGS's own properties, or SuperSplat's compressed ones (read_gaussians).
  bool gaussian = v && v->column("packed_position") >= 0;
  if (v && !gaussian) {
    gaussian = true;
    for (const char* p : {"f_dc_0", "opacity", "scale_0", "rot_0"}) gaussian &= v->column(p) >= 0;
  }
  k.gaussians = !k.faces && gaussian;
  return k;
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

// The bounds of the Gaussians that hold the most of the opacity: per axis, from the 1% to the 99%
// point of the opacity along it, grown by three of their opacity-weighted mean largest standard
// deviation (a Gaussian's reach). A capture's far floaters (sky, walls behind the cameras) hold
// little of it, and the bounds of every mean would frame them instead of the scene.
Bounds opacity_bounds(const GaussianCloud& g) {
  Bounds b;
  double reach = 0, weight = 0;
  for (size_t i = 0; i < g.size(); ++i) reach += g.opacity[i] * g.scale[i].maxCoeff(), weight += g.opacity[i];
  std::vector<std::pair<float, float>> along(g.size());  // (coordinate, opacity)
  for (int axis = 0; axis < 3; ++axis) {
    double total = 0;
    for (size_t i = 0; i < g.size(); ++i)
      along[i] = {g.position[i][axis], g.opacity[i]}, total += g.opacity[i];
    std::sort(along.begin(), along.end());
    double sum = 0;
    b.lo[axis] = along.front().first, b.hi[axis] = along.back().first;
    bool low = false;
    for (const auto& [x, o] : along) {
      sum += o;
      if (!low && sum >= 0.01 * total) b.lo[axis] = x, low = true;
      if (sum >= 0.99 * total) {
        b.hi[axis] = x;
        break;
      }
    }
  }
  const double grow = weight > 0 ? 3 * reach / weight : 0;
  b.lo.array() -= grow, b.hi.array() += grow;
  return b;
}

// A Gaussian splat capture's scene: its camera 0 where a cameras.json comes with it, else the
// framing of the bounds holding the most of its opacity.
nlohmann::json gaussian_scene(const std::string& path, const std::string& name,
                              const std::function<void(const std::string&)>& note) {
  nlohmann::json scene;
  scene["objects"] = nlohmann::json::array({{{"gaussians", {{"file", name}}}}});
  const std::string cameras = find_cameras_json(path);
  if (!cameras.empty()) {
    const CaptureCamera c = read_capture_camera(cameras, 0);
    // Named relative to the model's folder, as the object is: `--set camera.index=N` renders
    // another training view.
    const std::string from =
        std::filesystem::relative(cameras, std::filesystem::absolute(path).parent_path()).string();
    scene["camera"] = {{"from", from}, {"index", 0}};
    note(fmt::format("camera 0 of {} ({} cameras{}; --set camera.index=N for another)", cameras, c.count,
                     c.name.empty() ? "" : ", " + c.name));
    return scene;
  }
  // Only a framing reads the Gaussians here (the render reads them again).
  scene["camera"] = framing_camera(opacity_bounds(read_gaussians(path)), path);
  scene["camera"]["width"] = 512, scene["camera"]["height"] = 512;
  note(
      "no cameras.json beside it or two folders up: framed from the bounds of 98% of its opacity, y up (a "
      "COLMAP capture's world is often y down: --set 'camera.up=[0,-1,0]')");
  return scene;
}

}  // namespace

bool is_model_file(const std::string& path) {
  const std::string e = lower_extension(path);
  return (is_own_reader_extension(e) && e != ".json") || is_part_model(path);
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
  const PlyKind ply = e == ".ply" ? ply_kind(path) : PlyKind{true, false};
  if (e == ".splat" || ply.gaussians) return gaussian_scene(path, name, note);
  if (e == ".xyz" || !ply.faces) {
    // A cloud: its surfels are splatted, by forward mapping only.
    for (const Vec3& p : read_point_cloud(path).position) bounds.add(p);
    object = {{"points", {{"file", name}}}};
    scene["render"] = {{"mapping", "forward"}};
  } else if (is_part_model(path)) {
    bool uvs = true;
    for (const std::string& n : model_notes(path)) note(n);
    for (const ModelPart& part : load_model_parts(path)) {
      for (const Vec3& p : part.mesh.positions) bounds.add(p);
      uvs = uvs && part.mesh.has_uvs() && has_uv_area(part.mesh);
    }
    object = {{"mesh", {{"file", name}}}};
    if (!uvs) {  // its materials' factors need none, a texture would: spherical ones
      object["uv"] = {{"source", "spherical"}};
      note("a part without UVs (or with UVs without area): its materials on spherical UVs");
    }
  } else {
    const TriangleMesh mesh = load_mesh(path);
    for (const std::array<int, 3>& f : mesh.faces)
      for (int k = 0; k < 3; ++k) bounds.add(mesh.positions[f[k]]);
    object = {{"mesh", {{"file", name}}}};
    // Its materials, where it has a library to read them from: faces that name materials (usemtl)
    // without one (no mtllib, or a file that is not there) take the checker as a model without.
    std::error_code ec;
    const bool library = !mesh.materials.empty() && !mesh.material_library.empty() &&
                         std::filesystem::is_regular_file(mesh.material_library, ec);
    // Read here, before any note, so that a library the render would refuse (a map_Kd not
    // there) is refused in its one line.
    if (library) read_mtl(mesh.material_library);
    // Why its named materials cannot be read, said in the one line of what it renders with.
    const std::string unread =
        mesh.materials.empty() || library ? ""
        : mesh.material_library.empty()
            ? "its faces name materials (usemtl) but it names no library (mtllib)"
            : fmt::format("its material library {} is not there", mesh.material_library);
    const bool materials = library || !mesh.texture_file.empty();
    if (materials && !unread.empty()) note(unread);
    if (!materials && mesh.has_colors()) {  // its vertex colours alone (build_objects)
      if (!unread.empty()) note(unread + ": its vertex colours");
      scene["camera"] = framing_camera(bounds, path);
      scene["objects"] = nlohmann::json::array({object});
      return scene;
    }
    // UVs without area (has_uv_area) are as good as none.
    const bool uvs = mesh.has_uvs() && has_uv_area(mesh);
    if (!uvs) object["uv"] = {{"source", "spherical"}};
    // 16 squares a side, light grey and slate blue: both stand apart from the black background.
    if (!materials)
      object["texture"] = {
          {"procedural", "checker"}, {"checks", 16}, {"a", {0.8, 0.8, 0.8}}, {"b", {0.15, 0.2, 0.4}}};
    const std::string none =
        mesh.has_uvs() ? "UVs without area (every face's at one point or on a line)" : "no UVs";
    if (!uvs && !materials)
      note(unread.empty() ? none + " and no materials: a checker on spherical UVs"
                          : unread + ", and " + none + ": a checker on spherical UVs");
    else if (!uvs)
      note(none + ": its materials on spherical UVs");
    else if (!materials)
      note(unread.empty() ? "no materials: a checker on its UVs" : unread + ": a checker on its UVs");
  }
  if (is_part_model(path) && model_camera_count(path) > 0) {
    scene["camera"] = {{"from", name}, {"index", 0}};  // the file's own first camera
    note("its first camera");
  } else {
    scene["camera"] = framing_camera(bounds, path);
  }
  scene["objects"] = nlohmann::json::array({object});
  return scene;
}

}  // namespace splat
