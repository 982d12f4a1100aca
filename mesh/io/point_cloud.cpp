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
#include <queue>
#include <sstream>

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <Eigen/Eigenvalues>
#include <nanoflann.hpp>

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

// ---- the k nearest neighbours ----

struct CloudAdaptor {
  const std::vector<Vec3>& p;
  size_t kdtree_get_point_count() const { return p.size(); }
  double kdtree_get_pt(size_t i, size_t d) const { return p[i][static_cast<int>(d)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};
using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CloudAdaptor>,
                                                   CloudAdaptor, 3, uint32_t>;

// For each point its k nearest others (itself excluded), nearest first, ties by index: the same
// lists for any thread count. One search serves every estimate: a point's first k' <= k are its
// k' nearest.
struct Neighbours {
  size_t k = 0;
  std::vector<uint32_t> index;   ///< point i's j-th nearest at i * k + j
  std::vector<double> distance;  ///< and its distance
  std::vector<uint32_t> count;   ///< how many point i has (k, or fewer in a small cloud)
  // Point i's first min(k', count) neighbours, as [first, first + n).
  size_t n(size_t i, size_t k_wanted) const { return std::min<size_t>(count[i], k_wanted); }
};

Neighbours nearest_neighbours(const std::vector<Vec3>& p, int k) {
  const CloudAdaptor adaptor{p};
  KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  Neighbours nb;
  nb.k = static_cast<size_t>(std::max(k, 0));
  const size_t n = p.size(), want = std::min<size_t>(nb.k + 1, n);
  nb.index.resize(n * nb.k);
  nb.distance.resize(n * nb.k);
  nb.count.resize(n);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024), [&](const tbb::blocked_range<size_t>& range) {
    std::vector<uint32_t> index(want);
    std::vector<double> d2(want);
    std::vector<std::pair<double, uint32_t>> sorted;
    for (size_t i = range.begin(); i != range.end(); ++i) {
      const size_t found = tree.knnSearch(p[i].data(), want, index.data(), d2.data());
      sorted.clear();
      for (size_t j = 0; j < found; ++j)
        if (index[j] != i) sorted.emplace_back(d2[j], index[j]);
      std::sort(sorted.begin(), sorted.end());
      nb.count[i] = static_cast<uint32_t>(std::min(sorted.size(), nb.k));
      for (size_t j = 0; j < nb.count[i]; ++j) {
        nb.index[i * nb.k + j] = sorted[j].second;
        nb.distance[i * nb.k + j] = std::sqrt(sorted[j].first);
      }
    }
  });
  return nb;
}

// Unit normals from each point's first k neighbours, oriented (see the header).
std::vector<Vec3> normals_from(const std::vector<Vec3>& p, const Neighbours& nb, size_t k) {
  const size_t n = p.size();
  std::vector<Vec3> normal(n);
  // The neighbourhood's plane: its covariance's least eigenvector.
  tbb::parallel_for(size_t(0), n, [&](size_t i) {
    const uint32_t* nbr = nb.index.data() + i * nb.k;
    const size_t m = nb.n(i, k);
    Vec3 mean = p[i];
    for (size_t j = 0; j < m; ++j) mean += p[nbr[j]];
    mean /= static_cast<double>(m + 1);
    Mat3 c = (p[i] - mean) * (p[i] - mean).transpose();
    for (size_t j = 0; j < m; ++j) c += (p[nbr[j]] - mean) * (p[nbr[j]] - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(c);
    normal[i] = eig.eigenvectors().col(0).normalized();
  });
  // One orientation for all (Hoppe et al. 1992): from the point of largest x, whose normal is
  // turned to +x (outwards), along the neighbour graph's tree of most parallel normals (Prim's,
  // the edge cost 1 - |n_i . n_j|, ties by the points' indices), each normal turned to agree with
  // its parent's. Each point keeps its cheapest edge to the tree so far, and the queue holds a
  // point again only when that edge improves: a twelfth of the pushes of queueing every edge,
  // the same tree.
  std::vector<char> done(n, 0);
  std::vector<double> best(n, std::numeric_limits<double>::infinity());
  std::vector<uint32_t> parent(n, 0);
  size_t seed = 0;
  for (size_t i = 1; i < n; ++i)
    if (p[i].x() > p[seed].x()) seed = i;
  using Entry = std::pair<double, uint32_t>;  // cost, point
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
  for (size_t start = seed, components = 0; components < n; ++components) {
    if (normal[start].x() < 0) normal[start] = -normal[start];
    done[start] = 1;
    auto push = [&](uint32_t i) {
      const uint32_t* nbr = nb.index.data() + i * nb.k;
      for (size_t j = 0; j < nb.n(i, k); ++j) {
        const uint32_t to = nbr[j];
        if (done[to]) continue;
        const double cost = 1 - std::abs(normal[i].dot(normal[to]));
        if (cost < best[to] || (cost == best[to] && i < parent[to])) {
          if (cost < best[to]) queue.emplace(cost, to);
          best[to] = cost, parent[to] = i;
        }
      }
    };
    push(static_cast<uint32_t>(start));
    while (!queue.empty()) {
      const auto [cost, j] = queue.top();
      queue.pop();
      if (done[j] || cost != best[j]) continue;  // a stale entry: j has a cheaper one
      done[j] = 1;
      if (normal[j].dot(normal[parent[j]]) < 0) normal[j] = -normal[j];
      push(j);
    }
    // A part of the cloud the graph does not reach starts again from its own outermost point.
    start = n;
    for (size_t i = 0; i < n; ++i)
      if (!done[i] && (start == n || p[i].x() > p[start].x())) start = i;
    if (start == n) break;
  }
  return normal;
}

// The distance to each point's k-th nearest (0 without neighbours).
std::vector<double> radii_from(const Neighbours& nb, size_t k) {
  std::vector<double> r(nb.count.size());
  for (size_t i = 0; i < r.size(); ++i) {
    const size_t m = nb.n(i, k);
    r[i] = m == 0 ? 0 : nb.distance[i * nb.k + m - 1];
  }
  return r;
}

// pi d_k^2 / (k - 1/2) (see estimate_areas).
std::vector<double> areas_from(const Neighbours& nb, size_t k) {
  std::vector<double> a(nb.count.size());
  for (size_t i = 0; i < a.size(); ++i) {
    const size_t m = nb.n(i, k);
    const double dk = m == 0 ? 0 : nb.distance[i * nb.k + m - 1];
    a[i] = M_PI * dk * dk / (static_cast<double>(m) - 0.5);
  }
  return a;
}

}  // namespace

std::vector<Vec3> estimate_normals(const std::vector<Vec3>& p, int k) {
  return normals_from(p, nearest_neighbours(p, k), static_cast<size_t>(k));
}

std::vector<double> estimate_radii(const std::vector<Vec3>& p, int k) {
  return radii_from(nearest_neighbours(p, k), static_cast<size_t>(k));
}

std::vector<double> estimate_areas(const std::vector<Vec3>& p, int k) {
  return areas_from(nearest_neighbours(p, k), static_cast<size_t>(k));
}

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
  // One search for every estimate: the most neighbours any needs.
  const Neighbours nb = nearest_neighbours(
      cloud.position,
      std::max({kAreaNeighbours, has_normals ? 0 : kNormalNeighbours, has_radii ? 0 : kRadiusNeighbours}));
  if (!has_normals) {
    cloud.normal = normals_from(cloud.position, nb, kNormalNeighbours);
    report.normals = fmt::format("estimated (k = {})", kNormalNeighbours);
    for (size_t i = 0; i < cloud.size(); ++i)
      if (!cloud.normal[i].allFinite())
        input_error(fmt::format("{}: vertex {}", path, i), "no normal can be estimated from its neighbours");
  }
  if (!has_radii) {
    cloud.radius = radii_from(nb, kRadiusNeighbours);
    report.radii = fmt::format("spacing (k = {})", kRadiusNeighbours);
    for (size_t i = 0; i < cloud.size(); ++i)
      if (!(cloud.radius[i] > 0 && std::isfinite(cloud.radius[i])))
        input_error(fmt::format("{}: vertex {}", path, i),
                    "its neighbours coincide with it or lie out of range: no spacing to size its disc");
  }
  if (cloud.color.empty()) cloud.color.assign(cloud.size(), Vec3f(1, 1, 1));
  // Where no density can be had (a lone point, or neighbours coinciding with it), the splat
  // weighs as its disc's own unit, r^2.
  cloud.area = areas_from(nb, kAreaNeighbours);
  for (size_t i = 0; i < cloud.size(); ++i)
    if (!(cloud.area[i] > 0 && std::isfinite(cloud.area[i])))
      cloud.area[i] = cloud.radius[i] * cloud.radius[i];
  if (report_out) *report_out = report;
  return cloud;
}

void transform(PointCloud& c, double scale, const Vec3& rotate_deg, const Vec3& translate) {
  const Mat3 r = rotation_from_degrees(rotate_deg);
  for (Vec3& p : c.position) p = r * (p * scale) + translate;
  for (Vec3& n : c.normal) n = (r * n).normalized() * (scale < 0 ? -1.0 : 1.0);
  for (double& x : c.radius) x *= std::abs(scale);
  for (double& x : c.area) x *= scale * scale;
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
