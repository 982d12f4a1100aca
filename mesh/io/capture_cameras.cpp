#include "mesh/io/capture_cameras.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <nlohmann/json.hpp>

#include "core/base/error.hpp"
#include "core/base/files.hpp"

namespace splat {

CaptureCamera read_capture_camera(const std::string& path, int index, const std::string& name) {
  require_readable_file(path);
  std::ifstream in(path, std::ios::binary);
  const nlohmann::json cameras = nlohmann::json::parse(in, nullptr, false);
  if (!cameras.is_array() || cameras.empty())
    input_error(path, "not 3DGS's cameras.json (a JSON array of cameras with position, rotation, fx, fy)");
  if (!name.empty()) {
    index = -1;
    for (size_t i = 0; i < cameras.size() && index < 0; ++i)
      if (cameras[i].is_object() && cameras[i].value("img_name", "") == name) index = static_cast<int>(i);
    if (index < 0) input_error(path, "no camera has img_name '{}'", name);
  }
  if (index < 0 || static_cast<size_t>(index) >= cameras.size())
    input_error(path, "camera {} does not exist ({} cameras)", index, cameras.size());
  const nlohmann::json& c = cameras[index];
  auto number = [&](const char* key) {
    if (!c.is_object() || !c.contains(key) || !c[key].is_number())
      input_error(path, "camera {}: no number '{}'", index, key);
    return c[key].get<double>();
  };
  auto rows = [&](const char* key, size_t n) {
    return c.is_object() && c.contains(key) && c[key].is_array() && c[key].size() == n;
  };
  if (!rows("position", 3) || !rows("rotation", 3))
    input_error(path, "camera {}: a 3DGS camera has 'position' [x, y, z] and 'rotation' (3 rows of 3)",
                index);
  Vec3 eye;
  Mat3 r;
  for (int i = 0; i < 3; ++i) {
    const nlohmann::json& row = c["rotation"][i];
    if (!c["position"][i].is_number() || !row.is_array() || row.size() != 3)
      input_error(path, "camera {}: 'position' or 'rotation' row {} is not numbers", index, i);
    eye[i] = c["position"][i].get<double>();
    for (int j = 0; j < 3; ++j) {
      if (!row[j].is_number()) input_error(path, "camera {}: 'rotation' row {} is not numbers", index, i);
      r(i, j) = row[j].get<double>();
    }
  }
  const double fx = number("fx"), fy = number("fy"), width = number("width"), height = number("height");
  if (!(fy > 0) || !(width >= 1 && width <= kMaxImageSide) || !(height >= 1 && height <= kMaxImageSide) ||
      !eye.allFinite() || !r.allFinite() || !(std::abs(r.determinant() - 1) < 1e-3))
    input_error(path, "camera {}: not a camera (fy {}, size {} x {}, a rotation of determinant {})", index,
                fy, width, height, r.determinant());
  CaptureCamera out;
  out.count = cameras.size();
  out.name = c.value("img_name", "");
  CameraSpec& s = out.spec;
  s.eye = eye;
  s.target = eye + r.col(2);  // COLMAP's z forward
  s.up = -r.col(1);           // its y down
  s.fov_y_deg = 2 * std::atan(height / (2 * fy)) * 180 / std::numbers::pi;
  s.fx = fx, s.fy = fy;  // the principal point at the image's centre, as 3DGS projects
  s.width = static_cast<int>(std::lround(width)), s.height = static_cast<int>(std::lround(height));
  s.near = 0.2;  // 3DGS's rasterizer culls Gaussians nearer than 0.2
  return out;
}

std::string find_cameras_json(const std::string& path) {
  const std::filesystem::path folder = std::filesystem::absolute(path).parent_path();
  for (const std::filesystem::path& f :
       {folder / "cameras.json", folder.parent_path().parent_path() / "cameras.json"})
    if (std::filesystem::is_regular_file(f)) return f.lexically_normal().string();
  return "";
}

}  // namespace splat
