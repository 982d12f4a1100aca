#pragma once
/// Polygons into triangles, each triangle taking its own corners (so their UVs and normals stay
/// those of the file). A convex polygon is fanned from its first corner; a concave one is cut
/// by ear clipping in its plane (the plane of Newell's normal), which needs no new vertices.

#include <array>
#include <span>
#include <vector>

#include "core/geometry/linalg.hpp"

namespace splat {

/// The triangles of the simple polygon with these corners, in order, as indices into `corners`,
/// wound as the polygon is. A polygon of no area is fanned (its triangles are degenerate, which
/// mesh validation drops and counts). Empty for fewer than three corners, or for a polygon that
/// is not simple (one that crosses itself has no ear to cut).
std::vector<std::array<int, 3>> triangulate_polygon(std::span<const Vec3> corners);

}  // namespace splat
