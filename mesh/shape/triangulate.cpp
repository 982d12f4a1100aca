#include "mesh/shape/triangulate.hpp"

#include <cmath>

#include <fmt/format.h>

namespace splat {

namespace {

// Twice the signed area of (a, b, c) in the projection plane: > 0 when wound as the polygon.
double cross2(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

// Whether p lies inside or on triangle (a, b, c), wound counter-clockwise.
bool in_triangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
  return cross2(a, b, p) >= 0 && cross2(b, c, p) >= 0 && cross2(c, a, p) >= 0;
}

// Whether segments ab and cd cross at a point inside both (touching does not count).
bool segments_cross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross2(a, b, c), d2 = cross2(a, b, d), d3 = cross2(c, d, a), d4 = cross2(c, d, b);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

// Whether two edges of the polygon that share no corner cross.
bool crosses_itself(const std::vector<Vec2>& p) {
  const int n = static_cast<int>(p.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // neighbours across the end
      if (segments_cross(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n])) return true;
    }
  return false;
}

}  // namespace

std::vector<std::array<int, 3>> triangulate_polygon(std::span<const Vec3> corners, PolygonFault* fault) {
  const int n = static_cast<int>(corners.size());
  std::vector<std::array<int, 3>> out;
  auto refuse = [&](PolygonFault why) {
    if (fault) *fault = why;
    return std::vector<std::array<int, 3>>{};
  };
  if (fault) *fault = PolygonFault::none;
  if (n < 3) return out;
  if (n == 3) return {{0, 1, 2}};
  // Newell's normal: the polygon's plane, and by its sign the winding.
  Vec3 normal = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec3& a = corners[i];
    const Vec3& b = corners[(i + 1) % n];
    normal += Vec3((a.y() - b.y()) * (a.z() + b.z()), (a.z() - b.z()) * (a.x() + b.x()),
                   (a.x() - b.x()) * (a.y() + b.y()));
  }
  auto fan = [&] {
    for (int i = 1; i + 1 < n; ++i) out.push_back({0, i, i + 1});
    return out;
  };
  if (!normal.allFinite()) return fan();  // non-finite corners: validation drops and counts them
  if (!(normal.norm() > 0)) {
    // No area: all on one line (its fan is degenerate, for validation to count), or wound both
    // ways round, which crosses itself.
    for (int i = 2; i < n; ++i)
      if ((corners[i - 1] - corners[0]).cross(corners[i] - corners[0]).norm() > 0)
        return refuse(PolygonFault::crosses_itself);
    return fan();
  }
  // Project along the normal's largest axis, keeping the winding counter-clockwise.
  int axis = 0;
  normal.cwiseAbs().maxCoeff(&axis);
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  const double flip = normal[axis] < 0 ? -1 : 1;
  std::vector<Vec2> p(n);
  for (int i = 0; i < n; ++i) p[i] = Vec2(corners[i][u], flip * corners[i][v]);
  // Convex (every turn left, and once round: a pentagram turns left at every corner but twice
  // round): the fan from corner 0, as a polygon's triangles usually are. A polygon that turns one
  // way only and once round cannot cross itself, so this needs no test of its edges. Turning left
  // throughout, its edges' direction sweeps counter-clockwise and passes the +x direction once a
  // round: counted where an edge pointing below the x axis is followed by one on or above it (a
  // zero-length edge may count one too many: such a polygon is fanned after the edge test).
  bool convex = true;
  int rounds = 0;
  for (int i = 0; i < n && convex; ++i) {
    const Vec2 &a = p[i], &b = p[(i + 1) % n], &c = p[(i + 2) % n];
    convex = cross2(a, b, c) >= 0;
    rounds += (b - a).y() < 0 && (c - b).y() >= 0;
  }
  if (convex && rounds == 1) return fan();
  if (n > kMaxConcaveCorners) return refuse(PolygonFault::too_many_corners);
  if (crosses_itself(p)) return refuse(PolygonFault::crosses_itself);
  if (convex) return fan();
  // Ear clipping: a corner whose triangle with its neighbours turns left and holds no other
  // remaining corner is cut off, until three remain (a simple polygon always has an ear).
  std::vector<int> left(n);
  for (int i = 0; i < n; ++i) left[i] = i;
  while (left.size() > 3) {
    const int m = static_cast<int>(left.size());
    bool cut = false;
    // A flat corner (collinear with its neighbours) is cut only where no proper ear is left.
    for (int pass = 0; pass < 2 && !cut; ++pass)
      for (int k = 0; k < m && !cut; ++k) {
        const int a = left[(k + m - 1) % m], b = left[k], c = left[(k + 1) % m];
        const double turn = cross2(p[a], p[b], p[c]);
        if (pass == 0 ? !(turn > 0) : !(turn >= 0)) continue;  // a reflex corner is no ear
        // A corner on one of the ear's own (a keyhole's bridge visits two points twice) is not
        // inside it.
        bool empty = true;
        for (int q : left)
          if (q != a && q != b && q != c && p[q] != p[a] && p[q] != p[b] && p[q] != p[c] &&
              in_triangle(p[q], p[a], p[b], p[c]))
            empty = false;
        if (!empty) continue;
        out.push_back({a, b, c});
        left.erase(left.begin() + k);
        cut = true;
      }
    if (!cut) return refuse(PolygonFault::crosses_itself);  // not a simple polygon
  }
  out.push_back({left[0], left[1], left[2]});
  return out;
}

std::string polygon_fault_text(PolygonFault fault, size_t corners) {
  switch (fault) {
    case PolygonFault::crosses_itself:
      return fmt::format("a polygon of {} corners that crosses itself: it cannot be triangulated", corners);
    case PolygonFault::too_many_corners:
      return fmt::format("a concave polygon of {} corners: more than splat triangulates ({})", corners,
                         kMaxConcaveCorners);
    case PolygonFault::none:
      break;
  }
  return fmt::format("a polygon of {} corners", corners);
}

}  // namespace splat
