#pragma once
/// Convex polygons of a few corners: a cut by a half-plane (Sutherland-Hodgman) and the area.
/// The splatter cuts a footprint's support to its aspect with it; the sampler measures the part
/// of a triangle in a band of rows; the rasterizer cuts triangles to the near plane and the
/// guard band.

#include <cmath>

#include "core/geometry/linalg.hpp"

namespace splat {

/// A convex polygon of at most N corners, in order: points P in the plane, or in space for a
/// planar polygon cut by planes (the rasterizer's triangle against the near plane).
template <int N, class P = Vec2>
struct ConvexPolygon {
  P v[N];
  int n = 0;
  /// Past N corners (a polygon made non-convex by rounding) the corner is dropped, not written
  /// past the end.
  void push(const P& p) {
    if (n < N) v[n++] = p;
  }
};

/// The part of p where inside(u) >= 0, for an affine `inside` (a half-plane): the corners kept,
/// and where an edge crosses, the point at the fraction inside(u0) / (inside(u0) - inside(u1))
/// along it. A cut adds at most one corner to a convex polygon.
template <int N, class P, class F>
ConvexPolygon<N, P> clip(const ConvexPolygon<N, P>& p, F&& inside) {
  ConvexPolygon<N, P> cut;
  // Each corner's side once, and the next corner without (i + 1) % n: an integer division a
  // corner, in a cut the splatter makes for every rotated footprint.
  double f[N];
  for (int i = 0; i < p.n; ++i) f[i] = inside(p.v[i]);
  for (int i = 0; i < p.n; ++i) {
    const int j = i + 1 < p.n ? i + 1 : 0;
    const P &u0 = p.v[i], &u1 = p.v[j];
    const double f0 = f[i], f1 = f[j];
    if (f0 >= 0) cut.push(u0);
    if ((f0 >= 0) != (f1 >= 0)) cut.push(u0 + (u1 - u0) * (f0 / (f0 - f1)));
  }
  return cut;
}

/// The area (shoelace formula).
template <int N>
double area(const ConvexPolygon<N>& p) {
  double a = 0;
  for (int i = 0, j = p.n - 1; i < p.n; j = i++) a += p.v[j].x() * p.v[i].y() - p.v[i].x() * p.v[j].y();
  return std::abs(a) / 2;
}

}  // namespace splat
