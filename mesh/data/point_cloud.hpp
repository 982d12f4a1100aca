#pragma once
/// Surfel clouds (docs/points.md): points with a normal, a color and a radius, the discs that
/// surface splatting renders (Zwicker et al. 2001; Pfister et al. 2000), and what a cloud's file
/// may lack, estimated from each point's k nearest neighbours: the normal from the covariance of
/// the neighbourhood (its least eigenvector, Hoppe et al. 1992), oriented consistently by
/// propagating across the neighbour graph from the outermost point, which faces outwards; the
/// radius from the spacing; the area a point stands for. The files: mesh/io/point_cloud.hpp.

#include <cmath>
#include <utility>
#include <vector>

#include "core/geometry/linalg.hpp"

namespace splat {

struct PointCloud {
  std::vector<Vec3> position;
  std::vector<Vec3> normal;    ///< unit length
  std::vector<Vec3f> color;    ///< linear RGB
  std::vector<double> radius;  ///< the disc's radius, in the file's units
  /// The surface's area per point, pi d^2 / 15.5 with d the distance to the 16th nearest: what
  /// one surfel's splat stands for, so that its kernel's weight is scaled to it (docs/points.md).
  std::vector<double> area;
  size_t size() const { return position.size(); }
};

/// Neighbours for the estimates: 12 for a normal's plane, the 12th nearest for the radius, the
/// 16th for the density.
constexpr int kNormalNeighbours = 12, kRadiusNeighbours = 12, kAreaNeighbours = 16;

/// The estimates of a cloud from one search of the most neighbours any needs: its normals (if
/// `normals`), radii (if `radii`) and areas, each as its own estimate_* gives it. Points where
/// none can be had are left not finite (normals) or not positive (radii, areas) for the caller,
/// who knows the file, to refuse or replace.
struct CloudEstimates {
  std::vector<Vec3> normal;
  std::vector<double> radius, area;
};
CloudEstimates estimate_from_neighbours(const std::vector<Vec3>& position, bool normals, bool radii);

/// Unit normals from the k nearest neighbours, oriented consistently (see the header).
std::vector<Vec3> estimate_normals(const std::vector<Vec3>& position, int k = kNormalNeighbours);

/// Radii from the spacing: the distance to the k-th nearest neighbour, 2 spacings on a square
/// lattice and sqrt(3) on a hexagonal one. The kernel is as wide as the radius and weighted by the
/// point's share of the area (estimate_areas), so the weights sum to about 1; kernels this wide
/// bridge a sparse sampling's gaps, which a narrower one leaves below weight 0.5 (docs/points.md).
std::vector<double> estimate_radii(const std::vector<Vec3>& position, int k = kRadiusNeighbours);

/// The area per point: pi d_k^2 / (k - 1/2), d_k the distance to the k-th nearest (the disc of
/// radius d_k holds the point, its k - 1 nearer neighbours and about half of those at d_k: on a
/// square lattice the estimate is 1.01 of the cell, on a hexagonal one 0.94, on a Fibonacci
/// sphere the areas sum to the sphere's within 1%).
std::vector<double> estimate_areas(const std::vector<Vec3>& position, int k = kAreaNeighbours);

/// An orthonormal frame (e1, e2) of the plane normal to n: a surfel's tangent axes, the same for
/// its splat, its depth pass and its reference.
inline std::pair<Vec3, Vec3> surfel_frame(const Vec3& n) {
  const Vec3 axis = std::abs(n.x()) < 0.6 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 e1 = n.cross(axis).normalized();
  return {e1, n.normalized().cross(e1)};
}

/// Into the world as a scene object's transform moves a mesh: p -> R (s p) + t, normals turned
/// (and flipped by a negative scale), radii times |s|, areas times s^2.
void transform(PointCloud& cloud, double scale, const Vec3& rotate_deg, const Vec3& translate);

}  // namespace splat
