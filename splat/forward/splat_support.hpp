#pragma once
/// The splatter's support geometry (docs/design.md section 5, step 3): which screen pixels a
/// splat reaches. Its first-order box, used to bin and cull; its support in texture space (the
/// kernel's box or turned rectangle, clipped across the footprint's major axis), cut at the near
/// plane and mapped through its face's exact map to a screen polygon; and the rows of pixels of
/// that polygon, cut to the face's neighbourhood. Internal to the splatter (splat_prepare.hpp,
/// splat_tiles.cpp).

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/base/rounding.hpp"
#include "core/filters/filter.hpp"
#include "core/filters/kernel.hpp"
#include "core/geometry/footprint.hpp"
#include "core/geometry/polygon.hpp"
#include "splat/forward/polygon_band.hpp"
#include "splat/forward/splat_sums.hpp"
#include "splat/forward/splatter.hpp"

namespace splat::splatting {

// 64 x 64 pixels: fewer splats cross a tile's edge, where their part in each tile is computed
// anew (and a clipped one's mass once more before); docs/benchmarks.md has the measurement.
constexpr int kTile = 64;
static_assert(kTile % kSumBlock == 0, "a tile owns whole blocks of the sums (add_rows)");

struct Box {
  int x0, y0, x1, y1;  ///< pixels [x0, x1) x [y0, y1)
};

// What a splat needs in every tile it reaches, computed once.
template <class K>
struct Prepared {
  const Splat* splat = nullptr;
  typename K::Footprint fp;
  Box box;
  bool exact = false;         ///< u(x) - u_k = (rs . x, rt . x) / (rw . x), else J (x - x_k)
  bool depth = false;         ///< rw . x is the inverse depth
  float rs[3], rt[3], rw[3];  ///< the face map in the sample's level, about x_k, minus u_k
  bool clip = false;          ///< the support is cut to |du . e2| <= h2
  float e2x = 0, e2y = 1;     ///< minor singular direction of J, texture space
  float h2 = 0;               ///< half width kept across the major axis, texels
  float scale = 1;            ///< 1 / the clipped support's mass; 0: measured where splatted
  double det = 1;             ///< |det J|
  bool cut = false;           ///< cut to the face's image grown by the reach (FaceMap::edge)
  bool back = false;          ///< of a face whose sheet's back the eye sees (FaceMap::back)
  float edge[3][3];           ///< with `cut`: the grown edges a x + b y + c >= 0 (pixels)
  int n = 0;                  ///< corners of the support's screen polygon; 0: none, use the box
  float qx[8], qy[8];         ///< the polygon, convex (a projective map keeps lines straight)
  float qs[8];                ///< dx/dy of its edge into corner i (0 for a level edge)
};

// How far past its face's image a splat may reach, in pixels: three times the kernel's reach
// at a unit footprint, plus a pixel. A texel of the level of detail spans at most 3 px along
// its longest axis with a share of its point's weight above a third (texel_level: a level-0
// texel of the magnified ramp), and a minified one's kernel reaches its unit reach in pixels,
// so only supports that reach farther, the streaks of sliver UVs, are cut (prepare).
template <class K>
double reach_past_face(const K& kernel) {
  return 3 * kernel.half_extent(kernel.footprint(Mat2::Identity())).maxCoeff() + 1;
}

// The pixels whose centers lie in [lo, hi] are [first_pixel(lo), end_pixel(hi)), both bounded
// to +-1e9.
template <class T>
inline int first_pixel(T lo) {
  return ceil_int(lo - T(0.5));
}
template <class T>
inline int end_pixel(T hi) {
  return floor_int(hi - T(0.5)) + 1;
}

// Calls f(py, xa, xb) for the pixels [xa, xb) of every row py in [y0, y1) that the support may
// reach within [x0, x1): those whose centers lie within kSpanMargin of its screen polygon, or
// the whole rows without one. Outside it every weight is zero, so only zeros are skipped: on a
// rotated, anisotropic footprint the bounding box is several times the polygon.
constexpr float kSpanMargin = 0.05f;

// The pixels a splat of a face with an image (FaceMap::has_image) may reach: the face's bounding
// box grown by face_reach (reach_past_face). prepare() cuts every such splat's box to it.
inline Box near_face_box(const FaceMap& m, double face_reach) {
  return {first_pixel(m.x0 - face_reach), first_pixel(m.y0 - face_reach), end_pixel(m.x1 + face_reach),
          end_pixel(m.y1 + face_reach)};
}

// A splat cut to its face's neighbourhood (prepare): of row py's pixels [xa, xb), those whose
// centers lie within every grown edge of the face's screen triangle, a x + b y + c >= 0.
template <class K>
inline bool cut_span(const Prepared<K>& p, int py, int& xa, int& xb) {
  const float y = py + 0.5f;
  for (int e = 0; e < 3; ++e) {
    const float a = p.edge[e][0], v = p.edge[e][1] * y + p.edge[e][2];  // a x + v >= 0
    if (a > 0)
      xa = std::max(xa, first_pixel(-v / a));
    else if (a < 0)
      xb = std::min(xb, end_pixel(-v / a));
    else if (v < 0)
      return false;
  }
  return xa < xb;
}

template <class K, class F>
inline void for_each_span(const Prepared<K>& p, int x0, int x1, int y0, int y1, F&& f) {
  if (p.n == 0) {
    if (x0 < x1)
      for (int py = y0; py < y1; ++py) {
        int xa = x0, xb = x1;
        if (!p.cut || cut_span(p, py, xa, xb)) f(py, xa, xb);
      }
    return;
  }
  // The polygon's x-extent over the band of rows within the margin of each row's centers.
  const PolygonBand band(p.qx, p.qy, p.qs, p.n);
  constexpr int kRows = 64;
  for (int ya = y0; ya < y1; ya += kRows) {
    const int rows = std::min(kRows, y1 - ya);
    float xl[kRows], xr[kRows];
    band.extents(ya, rows, kSpanMargin, xl, xr);
    for (int r = 0; r < rows; ++r) {
      if (!(xl[r] <= xr[r])) continue;
      // centers px + 0.5 in [xl - margin, xr + margin]
      const int py = ya + r;
      int xa = std::max(x0, first_pixel(xl[r] - kSpanMargin)),
          xb = std::min(x1, end_pixel(xr[r] + kSpanMargin));
      if (xa < xb && (!p.cut || cut_span(p, py, xa, xb))) f(py, xa, xb);
    }
  }
}

// The offset of a pixel off the support.
constexpr float kFar = 1e15f;  // squared, still a float; any kernel is zero there

// Offsets and weights are computed in whole batches of kLanes: a loop with no scalar remainder.
// On a minified splat's two dozen pixels the remainders cost as much as the vector loops, so
// the buffers hold whole batches, and the lanes past the last pixel are computed and ignored.
constexpr int kLanes = 8;
static_assert((kLanes & (kLanes - 1)) == 0, "whole_lanes rounds up with a mask");
inline int whole_lanes(int n) {  // n >= 0: a mask, without the signed division's fix-up
  return (n + kLanes - 1) & ~(kLanes - 1);
}

// A box cut by two lines has at most 6 corners.
using Polygon = ConvexPolygon<8>;

// 1 / the clipped splat's mass |det J| sum w, bounded where the clip leaves little.
inline float clip_scale(double sum, double det) {
  return static_cast<float>(1 / std::max(sum * det, 0.05));
}

// What binning needs of a splat, for every splat of a batch. A splat whose support lies in one
// tile (most: a minified splat is a few pixels wide) is `deferred`: prepared by the thread that
// splats that tile, just before it does, so its 200-odd prepared bytes never cross between the
// cores (a slot written by one core and read by the other costs a cache miss per line) and take
// no slot in the batch's buffer.
template <class K>
struct Rough {
  const Splat* splat;
  typename K::Footprint fp;  ///< computed for the box, handed on to prepare()
  Box box;  ///< to bin by: deferred, the first-order box; else the prepared box (empty: out of view)
  bool deferred = false;
  bool clip = false;  ///< not deferred: the prepared splat's support is clipped
  bool cut = false;   ///< not deferred: cut to its face's image
};

// The first-order screen box of the splat's whole support, a pixel wider for rounding: it holds
// the box prepare() computes (clipping only shrinks the support, and the exact box is cut to
// the first-order one), so if it meets one tile the exact box meets no other, and if it misses
// the view the splat is out of view: the splatter's one cull, before any clip or face map (on a
// minified plane running past the view, nearly half of the splats). False where |det J| is zero
// or not finite: such a splat is prepared, and its box decides.
template <class K>
bool rough_box(const K& kernel, const Splat& s, typename K::Footprint& fp, Box& box) {
  Mat2 j;
  j << s.j11, s.j12, s.j21, s.j22;
  fp = kernel.footprint(j);
  const Vec2 h = kernel.half_extent(fp);
  const double det = std::abs(double(s.j11) * s.j22 - double(s.j12) * s.j21);
  if (!(det > 0) || !std::isfinite(det)) return false;
  // |A| h + 1 with A = J^-1 = adj(J) / det J
  double ex = (std::abs(double(s.j22)) * h.x() + std::abs(double(s.j12)) * h.y()) / det + 1;
  double ey = (std::abs(double(s.j21)) * h.x() + std::abs(double(s.j11)) * h.y()) / det + 1;
  if constexpr (requires { kernel.turned_support(fp); }) {
    // The turned rectangle's image, |A e1| r1 + |A e2| r2 (texture_support's polygon).
    const TurnedSupport t = kernel.turned_support(fp);
    const Vec2 a1 = j.inverse() * (t.r1 * t.e1), a2 = j.inverse() * (t.r2 * t.e2);
    ex = std::abs(a1.x()) + std::abs(a2.x()) + 1, ey = std::abs(a1.y()) + std::abs(a2.y()) + 1;
  }
  if (!std::isfinite(ex) || !std::isfinite(ey)) return false;
  box = {first_pixel(s.x - ex), first_pixel(s.y - ey), end_pixel(s.x + ex), end_pixel(s.y + ey)};
  return true;
}

// A screen rectangle being bounded: [x0, x1] x [y0, y1], empty until a point is added.
struct ScreenBounds {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  void add(double x, double y) {
    x0 = std::min(x0, x), x1 = std::max(x1, x);
    y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
};

// The texture-space support around u_k: the kernel's turned rectangle where it has one, else its
// box |du| <= h, cut across the footprint's major axis where the kernel allows it
// (clip_to_footprint) and the support policy asks.
template <class K>
Polygon texture_support(const K& kernel, const Mat2& j, const Vec2& h, SplatSupport support, Prepared<K>& p) {
  Polygon poly;
  if constexpr (requires { kernel.turned_support(p.fp); }) {
    // The support's own rectangle, turned to the footprint (kernel.hpp).
    const TurnedSupport t = kernel.turned_support(p.fp);
    for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
      poly.push(a * t.r1 * t.e1 + b * t.r2 * t.e2);
    return poly;
  }
  poly.push({-h.x(), -h.y()}), poly.push({h.x(), -h.y()}), poly.push({h.x(), h.y()}),
      poly.push({-h.x(), h.y()});
  if constexpr (requires { requires K::clip_to_footprint; }) {
    // A magnified level's sample (texel < 1) is splatted with the Jacobian of its lattice's
    // reconstruction along the magnified axes, not its own (magnified_jacobian): the clip's mass,
    // measured against |det J|, would be off; its support is a few of its texels, a pixel or so.
    if (support == SplatSupport::footprint && !(p.splat->texel < 1)) {
      const PrincipalFootprint pf = principal_footprint(j);
      // Across the major axis, keep the footprint's own aspect: the box's reach along e1 times
      // max(s2, 1) / max(s1, 1). An isotropic or axis-aligned footprint is left whole.
      const double reach1 = std::abs(h.x() * pf.e1.x()) + std::abs(h.y() * pf.e1.y());
      const double reach2 = std::abs(h.x() * pf.e2.x()) + std::abs(h.y() * pf.e2.y());
      const double h2 = std::sqrt(2.0) * reach1 * std::max(pf.s2, 1.0) / std::max(pf.s1, 1.0);
      if (reach2 > h2 * (1 + 1e-6)) {
        p.clip = true;
        p.e2x = static_cast<float>(pf.e2.x()), p.e2y = static_cast<float>(pf.e2.y());
        p.h2 = static_cast<float>(h2);
        for (double side : {1.0, -1.0})  // cut to side (du . e2) <= h2
          poly = clip(poly, [&](const Vec2& u) { return h2 - side * u.dot(pf.e2); });
      }
    }
  }
  return poly;
}

// The support past the camera's near plane cut off, as the rasterizer cuts a face there: on the
// face's plane the depth is affine in u (to_screen's last row), so the cut is a line in texture
// space. Beside the camera a texel's support can reach behind it, where the exact map has no
// bounded image. False when nothing of the support is in front.
inline bool cut_at_near_plane(const FaceMap& m, const Splat& s, const Vec2& h, Polygon& poly) {
  // depth(u_k + du) = d0 + ds du_s + dt du_t, du in this level's texels
  const double ds = m.to_screen(2, 0) * s.texel, dt = m.to_screen(2, 1) * s.texel;
  const double d0 = ds * s.u + dt * s.v + m.to_screen(2, 2);
  auto in_front = [&](const Vec2& du) { return d0 + ds * du.x() + dt * du.y() - m.near; };
  // The support lies in the box |du| <= h, where the depth is at least d0 - |ds| h_s - |dt| h_t:
  // one test for nearly every splat, and the corners only for those it does not clear.
  bool cut = false;
  if (!(d0 - std::abs(ds) * h.x() - std::abs(dt) * h.y() >= m.near))
    for (int vi = 0; vi < poly.n; ++vi) cut |= !(in_front(poly.v[vi]) >= 0);
  if (cut) poly = clip(poly, in_front);
  return poly.n >= 3;
}

// p's exact map: the face map in this level's texels and offset by u_k, rows
// (S / texel - u_k W, ...), taken about x_k, so near the splat the numerators are small and
// floats keep them exact. In double, then rounded once.
template <class K>
void exact_map_rows(const FaceMap& m, const Splat& s, Prepared<K>& p) {
  Mat3 r;
  const double per_texel = 1.0 / s.texel;  // exact: a texel is 2^L
  r.row(0) = m.to_texture.row(0) * per_texel - s.u * m.to_texture.row(2);
  r.row(1) = m.to_texture.row(1) * per_texel - s.v * m.to_texture.row(2);
  r.row(2) = m.to_texture.row(2);
  r.col(2) = r.col(0) * double(s.x) + r.col(1) * double(s.y) + r.col(2);  // r times the shift by x_k
  for (int c = 0; c < 3; ++c)
    p.rs[c] = static_cast<float>(r(0, c)), p.rt[c] = static_cast<float>(r(1, c)),
    p.rw[c] = static_cast<float>(r(2, c));
  p.exact = true;
  p.depth = m.has_depth;
}

// The support's corners through the face map m into `exact` and p's polygon; false if one lies
// behind the camera (the map then has no bounded image of it). Also sets p's exact map
// (exact_map_rows).
template <class K>
bool map_support(const FaceMap& m, const Splat& s, const Polygon& poly, Prepared<K>& p, ScreenBounds& exact) {
  bool mapped = true;
  for (int vi = 0; vi < poly.n; ++vi) {
    const Vec2& du = poly.v[vi];
    const Vec3 x = m.to_screen * Vec3((s.u + du.x()) * s.texel, (s.v + du.y()) * s.texel, 1.0);
    if (!(x.z() > 0)) {
      mapped = false;
      break;
    }
    exact.add(x.x() / x.z(), x.y() / x.z());
    p.qx[vi] = static_cast<float>(x.x() / x.z()), p.qy[vi] = static_cast<float>(x.y() / x.z());
  }
  // Exact weights past a corner behind the camera may lie outside the first-order polygon.
  p.n = mapped ? poly.n : 0;
  exact_map_rows(m, s, p);
  return mapped;
}

// The spans pay where the polygon fills less than 3/4 of its box (a rotated footprint): p.n
// stays, with its edges' slopes, only then.
template <class K>
void keep_spans(Prepared<K>& p, const ScreenBounds& box) {
  if (p.n == 0) return;
  double area = 0;
  for (int i = 0, j = p.n - 1; i < p.n; j = i++)
    area += double(p.qx[j]) * p.qy[i] - double(p.qx[i]) * p.qy[j];
  if (!(std::abs(area) / 2 < 0.75 * (box.x1 - box.x0) * (box.y1 - box.y0))) p.n = 0;
  for (int i = 0, j = p.n - 1; i < p.n; j = i++)  // the edges' slopes, only for spans kept
    p.qs[i] = p.qy[i] != p.qy[j] ? (p.qx[i] - p.qx[j]) / (p.qy[i] - p.qy[j]) : 0.0f;
}

}  // namespace splat::splatting
