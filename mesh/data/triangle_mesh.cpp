#include "mesh/data/triangle_mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <Eigen/Geometry>

namespace splat {

std::string TriangleMesh::to_string() const {
  return fmt::format("TriangleMesh({} vertices, {} faces, {})", positions.size(), faces.size(),
                     has_uvs() ? "UVs" : "no UVs");
}

MeshReport validate(TriangleMesh& mesh) {
  MeshReport r;
  r.faces_read = mesh.faces.size();
  // Pass 1: each face's fate. Duplicates by position, not index: readers (OpenMesh among them)
  // re-add a face that would make an edge non-manifold with fresh copies of its vertices. A
  // face's key is its corners in sorted order; sorting the keys finds the repeats (no
  // node per face, as a std::set would allocate), and the first face of each key is kept.
  enum Fate : uint8_t { kept, non_finite, degenerate, duplicate };
  std::vector<Fate> fate(mesh.faces.size(), kept);
  std::vector<std::pair<std::array<double, 9>, size_t>> keys;
  keys.reserve(mesh.faces.size());
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& idx = mesh.faces[f];
    bool finite = true;
    for (int k = 0; k < 3; ++k) {
      finite &= idx[k] >= 0 && idx[k] < static_cast<int>(mesh.positions.size()) &&
                mesh.positions[idx[k]].allFinite();
      if (mesh.has_uvs()) finite &= mesh.uvs[f][k].allFinite();
      if (!mesh.normals.empty()) finite &= mesh.normals[f][k].allFinite();
      if (mesh.has_colors()) finite &= mesh.colors[f][k].allFinite();
    }
    if (!finite) {
      fate[f] = non_finite;
      continue;
    }
    const Vec3 a = mesh.positions[idx[0]], b = mesh.positions[idx[1]], c = mesh.positions[idx[2]];
    const double scale = std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), (c - b).squaredNorm()});
    if (idx[0] == idx[1] || idx[1] == idx[2] || idx[0] == idx[2] ||
        (b - a).cross(c - a).squaredNorm() <= 1e-24 * scale * scale || scale == 0) {
      fate[f] = degenerate;
      continue;
    }
    std::array<Vec3, 3> sorted = {a, b, c};
    std::sort(sorted.begin(), sorted.end(), [](const Vec3& p, const Vec3& q) {
      return std::lexicographical_compare(p.data(), p.data() + 3, q.data(), q.data() + 3);
    });
    std::array<double, 9> key;
    for (int k = 0; k < 3; ++k)
      for (int c3 = 0; c3 < 3; ++c3) key[3 * k + c3] = sorted[k][c3];
    keys.emplace_back(key, f);
  }
  std::sort(keys.begin(), keys.end());
  for (size_t i = 1; i < keys.size(); ++i)
    if (!(keys[i - 1].first < keys[i].first)) fate[keys[i].second] = duplicate;  // equal keys
  // Pass 2: the kept faces, in their order.
  size_t out = 0;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    r.non_finite += fate[f] == non_finite, r.degenerate += fate[f] == degenerate;
    r.duplicate += fate[f] == duplicate;
    if (fate[f] != kept) continue;
    mesh.faces[out] = mesh.faces[f];
    if (mesh.has_uvs()) mesh.uvs[out] = mesh.uvs[f];
    if (!mesh.normals.empty()) mesh.normals[out] = mesh.normals[f];
    if (mesh.has_colors()) mesh.colors[out] = mesh.colors[f];
    if (!mesh.material.empty()) mesh.material[out] = mesh.material[f];
    ++out;
  }
  mesh.faces.resize(out);
  if (mesh.has_uvs()) mesh.uvs.resize(out);
  if (!mesh.normals.empty()) mesh.normals.resize(out);
  if (mesh.has_colors()) mesh.colors.resize(out);
  if (!mesh.material.empty()) mesh.material.resize(out);
  return r;
}

bool inward_wound(const TriangleMesh& mesh) {
  // About the centroid of the vertices, so a mesh far from the origin keeps its digits.
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : mesh.positions) c += p;
  if (!mesh.positions.empty()) c /= static_cast<double>(mesh.positions.size());
  double volume = 0;
  for (size_t f = 0; f < mesh.faces.size(); ++f)
    volume += (mesh.corner(f, 0) - c).dot((mesh.corner(f, 1) - c).cross(mesh.corner(f, 2) - c));
  return volume < 0;
}

void compute_normals(TriangleMesh& mesh) {
  std::vector<Vec3> vn(mesh.positions.size(), Vec3::Zero());
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const Vec3 n = (mesh.corner(f, 1) - mesh.corner(f, 0)).cross(mesh.corner(f, 2) - mesh.corner(f, 0));
    for (int k = 0; k < 3; ++k) vn[mesh.faces[f][k]] += n;  // |n| = 2 area: area weighting
  }
  mesh.normals.resize(mesh.faces.size());
  for (size_t f = 0; f < mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Vec3& n = vn[mesh.faces[f][k]];
      mesh.normals[f][k] = n.norm() > 0 ? Vec3(n.normalized()) : Vec3(0, 1, 0);
    }
}

Mat3 rotation_from_degrees(const Vec3& rotate_deg) {
  const Vec3 rad = rotate_deg * M_PI / 180;
  return (Eigen::AngleAxisd(rad.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rad.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rad.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

void transform(TriangleMesh& mesh, double scale, const Vec3& rotate_deg, const Vec3& translate) {
  const Mat3 r = rotation_from_degrees(rotate_deg);
  for (Vec3& p : mesh.positions) p = r * (p * scale) + translate;
  for (auto& corners : mesh.normals)
    for (Vec3& n : corners) n = (r * n).normalized();
  if (scale < 0)
    for (auto& corners : mesh.normals)
      for (Vec3& n : corners) n = -n;
}

Eigen::Matrix<double, 3, 2> tangent_frame(const TriangleMesh& mesh, size_t f, int w, int h) {
  // p(u) = p0 + T (u - u0) on the face: T [u1-u0, u2-u0] = [p1-p0, p2-p0].
  const Vec2 u0 = uv_to_texel(mesh.uvs[f][0], w, h), u1 = uv_to_texel(mesh.uvs[f][1], w, h),
             u2 = uv_to_texel(mesh.uvs[f][2], w, h);
  Mat2 du;
  du << u1 - u0, u2 - u0;
  Eigen::Matrix<double, 3, 2> dp;
  dp << mesh.corner(f, 1) - mesh.corner(f, 0), mesh.corner(f, 2) - mesh.corner(f, 0);
  if (std::abs(du.determinant()) < 1e-12) return Eigen::Matrix<double, 3, 2>::Zero();
  return dp * du.inverse();
}

bool has_uv_area(const TriangleMesh& mesh) {
  for (const auto& t : mesh.uvs) {
    const Vec2 a = t[1] - t[0], b = t[2] - t[0];
    if (a.x() * b.y() - a.y() * b.x() != 0) return true;
  }
  return false;
}

std::vector<int> welded_vertices(const TriangleMesh& mesh) {
  // Quantized to 1e-9 of the mesh's size: a seam's two copies come from sin and cos of 0 and
  // 2 pi, equal only to rounding. By sorting, not maps: a map's node per vertex is a serial cost
  // at the start of every forward render.
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Vec3& p : mesh.positions) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double quantum = std::max(1e-300, 1e-9 * (hi - lo).norm());
  using Key = std::array<long long, 3>;
  std::vector<std::pair<Key, int>> keys(mesh.positions.size());
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const Vec3 q = (mesh.positions[v] - lo) / quantum;
    keys[v] = {{std::llround(q.x()), std::llround(q.y()), std::llround(q.z())}, static_cast<int>(v)};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<int> id(mesh.positions.size());
  for (size_t i = 0, n = 0; i < keys.size(); ++i) {
    if (i > 0 && keys[i].first != keys[i - 1].first) ++n;
    id[keys[i].second] = static_cast<int>(n);
  }
  return id;
}

}  // namespace splat
