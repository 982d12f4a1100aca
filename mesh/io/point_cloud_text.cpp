#include "mesh/io/point_cloud_text.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "core/image/color.hpp"

namespace splat::detail {

namespace {

// The numbers of a line's remaining words, up to a '#' comment; `where` names the line.
std::vector<double> numbers(std::istringstream& words, const std::string& where) {
  std::vector<double> v;
  std::string w;
  while (words >> w) {
    if (w[0] == '#') break;
    char* end = nullptr;
    v.push_back(std::strtod(w.c_str(), &end));
    if (*end != '\0') input_error(where, "'{}' is not a number", w);
  }
  return v;
}

Vec3 unit_normal(const std::vector<double>& v, size_t first, const std::string& where) {
  const Vec3 n(v[first], v[first + 1], v[first + 2]);
  if (!n.allFinite() || !(n.norm() > 1e-12)) input_error(where, "a zero or non-finite normal");
  return n.normalized();
}

Vec3 finite_position(const std::vector<double>& v, const std::string& where) {
  const Vec3 p(v[0], v[1], v[2]);
  if (!p.allFinite()) input_error(where, "a coordinate that is not finite");
  return p;
}

}  // namespace

PointCloud read_xyz_cloud(const std::string& path, PointCloudReport& report, bool& has_normals) {
  std::ifstream in(path);
  if (!in) input_error(path, "cannot read the point cloud");
  report.format = "xyz";
  PointCloud cloud;
  std::string line;
  int columns = -1;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::string where = fmt::format("{}:{}", path, n);
    std::istringstream words(line);
    const std::vector<double> v = numbers(words, where);
    if (v.empty()) continue;
    if (v.size() != 3 && v.size() != 6)
      input_error(where, "expected x y z or x y z nx ny nz, got {} numbers", v.size());
    if (columns < 0) columns = static_cast<int>(v.size());
    if (static_cast<int>(v.size()) != columns)
      input_error(where, "{} numbers where the first line had {}", v.size(), columns);
    cloud.position.push_back(finite_position(v, where));
    if (columns == 6) cloud.normal.push_back(unit_normal(v, 3, where));
  }
  has_normals = columns == 6;
  return cloud;
}

PointCloud read_obj_cloud(const std::string& path, PointCloudReport& report, bool& has_normals) {
  std::ifstream in(path);
  if (!in) input_error(path, "cannot read the point cloud");
  report.format = "obj";
  PointCloud all;
  std::vector<int> vn_line;  // each normal's line, to name a count that does not match
  std::vector<long> points;  // `p` elements' vertices, 0-based
  int colored = -1;          // whether the vertices carry r g b (all or none)
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::string where = fmt::format("{}:{}", path, n);
    std::istringstream words(line);
    std::string tag;
    if (!(words >> tag) || tag[0] == '#') continue;
    if (tag == "v") {
      const std::vector<double> v = numbers(words, where);
      if (v.size() != 3 && v.size() != 6)
        input_error(where, "expected v x y z or v x y z r g b, got {} numbers", v.size());
      if (colored < 0) colored = v.size() == 6;
      if (colored != (v.size() == 6))
        input_error(where, "a vertex {} color where the first had {}", v.size() == 6 ? "with a" : "without a",
                    colored ? "one" : "none");
      all.position.push_back(finite_position(v, where));
      if (colored) {
        // OBJ's vertex colors are display values in [0, 1]: sRGB-encoded, decoded as 8-bit
        // textures' are.
        Vec3f c;
        for (int a = 0; a < 3; ++a) {
          if (!(v[3 + a] >= 0 && v[3 + a] <= 1))
            input_error(where, "a color component ({}) outside [0, 1]", v[3 + a]);
          c[a] = srgb_to_linear(static_cast<float>(v[3 + a]));
        }
        all.color.push_back(c);
      }
    } else if (tag == "vn") {
      const std::vector<double> v = numbers(words, where);
      if (v.size() != 3) input_error(where, "expected vn nx ny nz, got {} numbers", v.size());
      all.normal.push_back(unit_normal(v, 0, where));
      vn_line.push_back(n);
    } else if (tag == "p") {
      const std::vector<double> v = numbers(words, where);
      for (double x : v) {
        // 1-based, or negative: counted back from the last vertex read so far. In doubles, exact
        // for any count, so that no index is converted before it is known to be one.
        const double count = static_cast<double>(all.size());
        const double k = x > 0 ? x - 1 : count + x;
        if (!(x == std::floor(x)) || x == 0 || !(k >= 0 && k < count))
          input_error(where, "point {} names no vertex read so far ({} of them)", x, all.size());
        points.push_back(static_cast<long>(k));
      }
    } else if (tag == "f" || tag == "l") {
      input_error(where, "a {}: this file has faces or lines, which a \"mesh\" object reads",
                  tag == "f" ? "face" : "line");
    }
    // vt, o, g, s, mtllib, usemtl and the rest say nothing about points.
  }
  if (!all.normal.empty() && all.normal.size() != all.size())
    input_error(fmt::format("{}:{}", path, vn_line.back()),
                "{} normals for {} vertices: without faces, normals pair with vertices in order only if one "
                "each",
                all.normal.size(), all.size());
  has_normals = !all.normal.empty();
  if (colored == 1) report.colors = "float, sRGB";
  if (points.empty()) return all;
  PointCloud cloud;
  for (long k : points) {
    cloud.position.push_back(all.position[k]);
    if (has_normals) cloud.normal.push_back(all.normal[k]);
    if (!all.color.empty()) cloud.color.push_back(all.color[k]);
  }
  return cloud;
}

}  // namespace splat::detail
