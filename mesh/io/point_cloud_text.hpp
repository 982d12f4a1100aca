#pragma once
/// The text point formats (docs/points.md), for read_point_cloud: XYZ, "x y z" or "x y z nx ny nz"
/// a line; and OBJ's points, `v x y z [r g b]` with `vn` normals one per vertex in order (a cloud
/// has no faces to pair them) and, if present, `p` elements naming which vertices are points.

#include <string>

#include "mesh/io/point_cloud.hpp"

namespace splat::detail {

PointCloud read_xyz_cloud(const std::string& path, PointCloudReport& report, bool& has_normals);
PointCloud read_obj_cloud(const std::string& path, PointCloudReport& report, bool& has_normals);

}  // namespace splat::detail
