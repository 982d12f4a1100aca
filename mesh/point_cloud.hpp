#pragma once
/// Surfel clouds (docs/points.md): points with a normal, a color and a radius, the discs that
/// surface splatting renders (Zwicker et al. 2001; Pfister et al. 2000). Read from PLY (ASCII and
/// binary) or XYZ files; what a file lacks is estimated from each point's k nearest neighbours:
/// the normal from the covariance of the neighbourhood (its least eigenvector, Hoppe et al. 1992),
/// oriented consistently by propagating across the neighbour graph from the outermost point,
/// which faces outwards; the radius from the spacing.

#include <string>
#include <vector>

#include "core/linalg.hpp"

namespace splat {

struct PointCloud {
  std::vector<Vec3> position;
  std::vector<Vec3> normal;    ///< unit length
  std::vector<Vec3f> color;    ///< linear RGB
  std::vector<double> radius;  ///< the disc's radius, in the file's units
  size_t size() const { return position.size(); }
};

/// What a cloud's file held and what was estimated, for a render's stats.
struct PointCloudReport {
  std::string format;            ///< "ply ascii", "ply binary_little_endian", "xyz"
  std::string normals = "file";  ///< "file" or "estimated (k = 12)"
  std::string colors = "white";  ///< "uchar, sRGB", "float, linear" or "white"
  std::string radii;             ///< the property read ("radius", "psz", "scale") or "spacing (k = 6)"
};

/// Neighbours for the estimates: 12 for a normal's plane, the 6th nearest for the spacing.
constexpr int kNormalNeighbours = 12, kRadiusNeighbours = 6;

/// Reads path (.ply or .xyz) and completes what it lacks. An InputError names the file and the
/// line or vertex of anything that cannot be a cloud: no points, a coordinate, normal, color or
/// radius that is not finite, a zero normal, a negative radius, a body shorter than its header's
/// count, fewer than 3 points where a normal or radius must be estimated.
PointCloud read_point_cloud(const std::string& path, PointCloudReport* report = nullptr);

/// Unit normals from the k nearest neighbours, oriented consistently (see the header).
std::vector<Vec3> estimate_normals(const std::vector<Vec3>& position, int k = kNormalNeighbours);

/// Radii from the spacing: the distance to the k-th nearest neighbour. On a square lattice of
/// spacing h that is sqrt(2) h, on a hexagonal one h: the discs overlap their neighbours', and a
/// kernel as wide as the radius leaves no pixel of a surface's interior below weight 0.5 on the
/// bunny's vertices, where the mean distance to the 8 nearest left 191 (docs/points.md).
std::vector<double> estimate_radii(const std::vector<Vec3>& position, int k = kRadiusNeighbours);

/// Into the world as a scene object's transform moves a mesh: p -> R (s p) + t, normals turned
/// (and flipped by a negative scale), radii times |s|.
void transform(PointCloud& cloud, double scale, const Vec3& rotate_deg, const Vec3& translate);

/// A binary little-endian PLY of the cloud: x y z nx ny nz (float), red green blue (uchar,
/// sRGB-encoded), radius (float). Written whole or not at all.
void write_point_cloud_ply(const std::string& path, const PointCloud& cloud);

}  // namespace splat
