#pragma once
/// Polygons into triangles, each triangle taking its own corners (so their UVs and normals stay
/// those of the file). A convex polygon is fanned from its first corner; a concave one is cut
/// by ear clipping in its plane (the plane of Newell's normal), which needs no new vertices.

#include <array>
#include <span>
#include <string>
#include <vector>

#include "core/geometry/linalg.hpp"

namespace splat {

/// Why triangulate_polygon gave no triangles for a polygon of three corners or more.
enum class PolygonFault { none, crosses_itself, too_many_corners };

/// Ear clipping and the test that a polygon does not cross itself take time quadratic in its
/// corners, some seconds at this many: a concave polygon of more is refused, so a file of one
/// long f line cannot hold a render for hours. A convex one of any size is fanned in linear time.
constexpr int kMaxConcaveCorners = 1 << 14;

/// The triangles of the simple polygon with these corners, in order, as indices into `corners`,
/// wound as the polygon is. A polygon of no area is fanned (its triangles are degenerate, which
/// mesh validation drops and counts). Empty for fewer than three corners, for a polygon that is
/// not simple (one that crosses itself has no ear to cut), or for a concave one of more than
/// kMaxConcaveCorners corners; `fault` says which.
std::vector<std::array<int, 3>> triangulate_polygon(std::span<const Vec3> corners,
                                                    PolygonFault* fault = nullptr);

/// A refusal's words for a polygon of `corners` corners: "a polygon of 6 corners that crosses
/// itself: it cannot be triangulated".
std::string polygon_fault_text(PolygonFault fault, size_t corners);

}  // namespace splat
