#pragma once
/// Surfel clouds' files (docs/points.md): PLY (ASCII and binary), XYZ or OBJ (its points:
/// vertices without faces); what a file lacks is estimated (mesh/data/point_cloud.hpp).

#include <string>

#include "mesh/data/point_cloud.hpp"

namespace splat {

/// What a cloud's file held and what was estimated, for a render's stats.
struct PointCloudReport {
  std::string format;            ///< "ply ascii", "ply binary_little_endian", "xyz", "obj"
  std::string normals = "file";  ///< "file" or "estimated (k = 12)"
  std::string colors = "white";  ///< "uchar, sRGB", "float, linear" or "white"
  std::string radii;             ///< the property read ("radius", "psz", "scale") or "spacing (k = 12)"
};

/// Reads path (.ply, .xyz or .obj) and completes what it lacks. An InputError names the file and the
/// line or vertex of anything that cannot be a cloud: no points, a coordinate, normal, color or
/// radius that is not finite, a zero normal, a negative radius, a body shorter than its header's
/// count, fewer than 3 points where a normal or radius must be estimated.
PointCloud read_point_cloud(const std::string& path, PointCloudReport* report = nullptr);

/// A binary little-endian PLY of the cloud: x y z nx ny nz (float), red green blue (uchar,
/// sRGB-encoded), radius (float). Written whole or not at all.
void write_point_cloud_ply(const std::string& path, const PointCloud& cloud);

}  // namespace splat
