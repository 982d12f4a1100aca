#include "mesh/io/point_cloud.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/base/input_files.hpp"
#include "core/image/color.hpp"
#include "mesh/data/triangle_mesh.hpp"
#include "mesh/io/ply_file.hpp"
#include "mesh/io/point_cloud_text.hpp"

namespace splat {

namespace {

// Which vertex property fills which field, by name.
struct VertexLayout {
  int x = -1, y = -1, z = -1, nx = -1, ny = -1, nz = -1, r = -1, g = -1, b = -1, radius = -1;
  std::string radius_name;
  PlyType color_type = PlyType::uint8;
};

VertexLayout vertex_layout(const std::string& path, const std::vector<PlyProperty>& properties) {
  VertexLayout l;
  for (size_t i = 0; i < properties.size(); ++i) {
    const PlyProperty& p = properties[i];
    const int k = static_cast<int>(i);
    const std::string& n = p.name;
    if (n == "x")
      l.x = k;
    else if (n == "y")
      l.y = k;
    else if (n == "z")
      l.z = k;
    else if (n == "nx")
      l.nx = k;
    else if (n == "ny")
      l.ny = k;
    else if (n == "nz")
      l.nz = k;
    else if (n == "red" || n == "r")
      l.r = k, l.color_type = p.type;
    else if (n == "green" || n == "g")
      l.g = k;
    else if (n == "blue" || n == "b")
      l.b = k;
    // The disc's radius under its usual names; the first found wins.
    else if ((n == "radius" || n == "psz" || n == "scale") && l.radius < 0)
      l.radius = k, l.radius_name = n;
  }
  if (l.x < 0 || l.y < 0 || l.z < 0) input_error(path, "the vertex element has no x, y and z");
  if ((l.nx < 0) != (l.ny < 0) || (l.nx < 0) != (l.nz < 0))
    input_error(path, "the vertex element has some of nx, ny, nz but not all three");
  if ((l.r < 0) != (l.g < 0) || (l.r < 0) != (l.b < 0))
    input_error(path, "the vertex element has some of red, green, blue but not all three");
  return l;
}

// 8- and 16-bit colors are sRGB-encoded, as 8-bit textures are; float colors are linear.
float decode_color(double v, PlyType t) {
  switch (t) {
    case PlyType::uint8:
      return srgb_to_linear(static_cast<float>(v / 255));
    case PlyType::uint16:
      return srgb_to_linear(static_cast<float>(v / 65535));
    default:
      return static_cast<float>(v);
  }
}

PointCloud read_ply_cloud(const std::string& path, PointCloudReport& report, bool& has_normals,
                          bool& has_radii) {
  PointCloud cloud;
  VertexLayout l;
  read_ply_vertices(
      path, "point cloud",
      [&](const PlyVertices& e) {
        report.format = e.format;
        l = vertex_layout(path, e.properties);
        has_normals = l.nx >= 0, has_radii = l.radius >= 0;
        if (l.r >= 0)
          report.colors = l.color_type == PlyType::uint8 || l.color_type == PlyType::uint16
                              ? fmt::format("{}, sRGB", l.color_type == PlyType::uint8 ? "uchar" : "ushort")
                              : "float, linear";
        if (has_radii) report.radii = l.radius_name;
        cloud.position.reserve(e.count);
      },
      [&](const std::vector<double>& v, const std::string& where) {
        const Vec3 p(v[l.x], v[l.y], v[l.z]);
        if (!p.allFinite()) input_error(where, "a coordinate that is not finite");
        cloud.position.push_back(p);
        if (has_normals) {
          const Vec3 n(v[l.nx], v[l.ny], v[l.nz]);
          if (!n.allFinite() || !(n.norm() > 1e-12)) input_error(where, "a zero or non-finite normal");
          cloud.normal.push_back(n.normalized());
        }
        if (l.r >= 0) {
          const Vec3f c(decode_color(v[l.r], l.color_type), decode_color(v[l.g], l.color_type),
                        decode_color(v[l.b], l.color_type));
          if (!c.allFinite() || c.minCoeff() < 0)
            input_error(where, "a color that is negative or not finite");
          cloud.color.push_back(c);
        }
        if (has_radii) {
          const double r = v[l.radius];
          if (!(std::isfinite(r) && r > 0)) input_error(where, "a radius ({}) that is not positive", r);
          cloud.radius.push_back(r);
        }
      });
  return cloud;
}

}  // namespace

PointCloud read_point_cloud(const std::string& path, PointCloudReport* report_out) {
  note_input_file(path);
  PointCloudReport report;
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), ::tolower);
  bool has_normals = false, has_radii = false;
  PointCloud cloud;
  if (extension == ".ply")
    cloud = read_ply_cloud(path, report, has_normals, has_radii);
  else if (extension == ".xyz")
    cloud = detail::read_xyz_cloud(path, report, has_normals);
  else if (extension == ".obj")
    cloud = detail::read_obj_cloud(path, report, has_normals);
  else
    input_error(path, "not a point cloud file (valid: .ply, .xyz, .obj)");
  if (cloud.size() == 0) input_error(path, "the point cloud has no points");
  if ((!has_normals || !has_radii) && cloud.size() < 3)
    input_error(path, "{} point(s): too few to estimate {} from neighbours", cloud.size(),
                has_normals ? "radii" : "normals");
  // An estimate can fail where the file is valid: coordinates near a double's range square to
  // infinity, and coincident points have no spacing. Refused, never rendered.
  CloudEstimates estimates = estimate_from_neighbours(cloud.position, !has_normals, !has_radii);
  if (!has_normals) {
    cloud.normal = std::move(estimates.normal);
    report.normals = fmt::format("estimated (k = {})", kNormalNeighbours);
    for (size_t i = 0; i < cloud.size(); ++i)
      if (!cloud.normal[i].allFinite())
        input_error(fmt::format("{}: vertex {}", path, i), "no normal can be estimated from its neighbours");
  }
  if (!has_radii) {
    cloud.radius = std::move(estimates.radius);
    report.radii = fmt::format("spacing (k = {})", kRadiusNeighbours);
    for (size_t i = 0; i < cloud.size(); ++i)
      if (!(cloud.radius[i] > 0 && std::isfinite(cloud.radius[i])))
        input_error(fmt::format("{}: vertex {}", path, i),
                    "its neighbours coincide with it or lie out of range: no spacing to size its disc");
  }
  if (cloud.color.empty()) cloud.color.assign(cloud.size(), Vec3f(1, 1, 1));
  // Where no density can be had (a lone point, or neighbours coinciding with it), the splat
  // weighs as its disc's own unit, r^2.
  cloud.area = std::move(estimates.area);
  for (size_t i = 0; i < cloud.size(); ++i)
    if (!(cloud.area[i] > 0 && std::isfinite(cloud.area[i])))
      cloud.area[i] = cloud.radius[i] * cloud.radius[i];
  if (report_out) *report_out = report;
  return cloud;
}

void write_point_cloud_ply(const std::string& path, const PointCloud& c) {
  std::string out = fmt::format(
      "ply\nformat binary_little_endian 1.0\ncomment splat points\nelement vertex {}\n"
      "property float x\nproperty float y\nproperty float z\nproperty float nx\nproperty float ny\n"
      "property float nz\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
      "property float radius\nend_header\n",
      c.size());
  auto put = [&](auto v) { append_little_endian(out, v); };
  for (size_t i = 0; i < c.size(); ++i) {
    for (int a = 0; a < 3; ++a) put(static_cast<float>(c.position[i][a]));
    for (int a = 0; a < 3; ++a) put(static_cast<float>(c.normal[i][a]));
    for (int a = 0; a < 3; ++a) put(linear_to_srgb8(c.color[i][a]));
    put(static_cast<float>(c.radius[i]));
  }
  write_file_atomic(path, out);
}

}  // namespace splat
