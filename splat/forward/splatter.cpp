#include "splat/forward/splatter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include "core/error.hpp"
#include "core/filters/kernels.hpp"
#include "core/footprint.hpp"
#include "core/parallel.hpp"
#include "core/polygon.hpp"
#include "core/rounding.hpp"
#include "core/sinc_batch.hpp"
#include "splat/forward/exact_offsets.hpp"
#include "splat/forward/polygon_band.hpp"
#include "splat/forward/splat_sums.hpp"

namespace splat {

namespace {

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
  float edge[3][3];           ///< with `cut`: the grown edges a x + b y + c >= 0 (pixels)
  int n = 0;                  ///< corners of the support's screen polygon; 0: none, use the box
  float qx[8], qy[8];         ///< the polygon, convex (a projective map keeps lines straight)
  float qs[8];                ///< dx/dy of its edge into corner i (0 for a level edge)
};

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
  const PolygonBand band(p.qx, p.qy, p.qs, p.n);
  for (int py = y0; py < y1; ++py) {
    // The polygon's x-extent over the band of rows within the margin of this row's centers.
    float xl, xr;
    if (!band.extent(py + 0.5f - kSpanMargin, py + 0.5f + kSpanMargin, xl, xr)) continue;
    // centers px + 0.5 in [xl - margin, xr + margin]
    int xa = std::max(x0, first_pixel(xl - kSpanMargin)), xb = std::min(x1, end_pixel(xr + kSpanMargin));
    if (xa < xb && (!p.cut || cut_span(p, py, xa, xb))) f(py, xa, xb);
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

// The screen offsets x - x_k of the pixel centers of row py from xa to xa + n, appended at dx
// and dy (whole_lanes(n) of them): a splat's rows are gathered so their offsets are computed in
// one loop (a minified splat's rows are a few pixels long, too short for a vector loop each).
inline void row_centers(const Splat& s, int xa, int py, int n, float* dx, float* dy) {
  const float ry = py + 0.5f - s.y;
#if defined(__SSE2__)
  // Four lanes a step, in SSE2 (GCC left the loop below scalar: 13 instructions a pixel).
  const __m128i iota = _mm_setr_epi32(0, 1, 2, 3);
  const __m128 half = _mm_set1_ps(0.5f), sx = _mm_set1_ps(s.x), vy = _mm_set1_ps(ry);
  for (int m = 0; m < whole_lanes(n); m += 4) {
    const __m128 x = _mm_cvtepi32_ps(_mm_add_epi32(_mm_set1_epi32(xa + m), iota));
    _mm_storeu_ps(dx + m, _mm_sub_ps(_mm_add_ps(x, half), sx));
    _mm_storeu_ps(dy + m, vy);
  }
#else
  for (int m = 0; m < whole_lanes(n); ++m) dx[m] = static_cast<float>(xa + m) + 0.5f - s.x, dy[m] = ry;
#endif
}

// The texture offsets du = u(x) - u_k of whole_lanes(n) pixel centers at screen offsets
// (dx, dy), exactly through the face map where it is known (exact_offsets; else J (x - x_k)),
// and their depths 1 / w (0 if none). A pixel off the support (its ray misses the face's plane
// in front of the camera, or the clip cuts it) gets the offset kFar, where every kernel is zero.
template <class K>
inline void offsets(const Prepared<K>& p, const Splat& s, const float* __restrict dx,
                    const float* __restrict dy, int n, float* __restrict ds, float* __restrict dt,
                    float* __restrict depth) {
  // Everything in locals, so the compiler knows the stores cannot change it and vectorizes.
  const float h2 = p.clip ? p.h2 : std::numeric_limits<float>::infinity(), e2x = p.e2x, e2y = p.e2y;
  if (p.exact) {
    ExactMap map;
    for (int c = 0; c < 3; ++c) map.rs[c] = p.rs[c], map.rt[c] = p.rt[c], map.rw[c] = p.rw[c];
    map.e2x = e2x, map.e2y = e2y, map.h2 = h2, map.depth = p.depth;
    exact_offsets(map, dx, dy, whole_lanes(n), kFar, ds, dt, depth);
  } else {
    const float j11 = s.j11, j12 = s.j12, j21 = s.j21, j22 = s.j22;
    for (int m = 0; m < whole_lanes(n); ++m) {
      const float a = j11 * dx[m] + j12 * dy[m], b = j21 * dx[m] + j22 * dy[m];
      const bool in = std::abs(a * e2x + b * e2y) <= h2;
      ds[m] = in ? a : kFar, dt[m] = in ? b : kFar;
      depth[m] = 0;
    }
  }
}

// The kernel's weights at n texture offsets (a batched kernel's at whole_lanes(n)).
template <class K>
inline void offset_weights(const K& kernel, const Prepared<K>& p, const float* ds, const float* dt,
                           float* weight, int n) {
  if constexpr (requires { kernel.batch_weights(p.fp, ds, dt, weight, n); })
    kernel.batch_weights(p.fp, ds, dt, weight, whole_lanes(n));
  else
    for (int m = 0; m < n; ++m) weight[m] = kernel.weight(p.fp, ds[m], dt[m]);
}

// The weights of the n pixels of row py from xa (n <= kTile), and their depths, for a clipped
// splat's mass: the tiles' own evaluation element by element, so the two sum the same numbers.
template <class K>
inline void row_weights(const K& kernel, const Prepared<K>& p, int xa, int py, int n, float* weight,
                        float* depth) {
  float dx[kTile], dy[kTile], ds[kTile], dt[kTile];
  row_centers(*p.splat, xa, py, n, dx, dy);
  offsets(p, *p.splat, dx, dy, n, ds, dt, depth);
  offset_weights(kernel, p, ds, dt, weight, n);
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

// The support's corners through the face map m into `exact` and p's polygon; false if one lies
// behind the camera (the map then has no bounded image of it). Also sets p's exact map: the face
// map in this level's texels and offset by u_k, rows (S / texel - u_k W, ...), taken about x_k,
// so near the splat the numerators are small and floats keep them exact.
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

// 1 / the clipped kernel's mass |det J| sum_x w(x) over the pixel lattice the splat lands on (the
// lattice sum of the whole kernel is 1 / |det J|), so the splat still carries weight 1. A box
// inside one tile is measured there, from the weights it splats (clip_mass): 0.
template <class K>
float clipped_scale(const K& kernel, const Prepared<K>& p, int width, int height) {
  const Box& b = p.box;
  if (b.x0 >= 0 && b.y0 >= 0 && b.x1 <= width && b.y1 <= height && b.x0 / kTile == (b.x1 - 1) / kTile &&
      b.y0 / kTile == (b.y1 - 1) / kTile)
    return 0;
  double sum = 0;
  float weight[kTile], depth[kTile];
  for_each_span(p, p.box.x0, p.box.x1, p.box.y0, p.box.y1, [&](int py, int xa, int xb) {
    for (int x = xa; x < xb; x += kTile) {
      const int n = std::min(kTile, xb - x);
      row_weights(kernel, p, x, py, n, weight, depth);
      for (int m = 0; m < n; ++m) sum += weight[m];
    }
  });
  return clip_scale(sum, p.det);
}

// Into p, a slot of the batch's buffer reused from batch to batch (or a tile's own): written in
// place (a returned Prepared was a copy of its 200-odd bytes per splat), so the fields read
// without a flag set are reset first. fp is the footprint rough_box() computed; a splat its box
// found out of view never comes here.
template <class K>
void prepare(const K& kernel, const Splat& s, const std::vector<FaceMap>& maps, SplatSupport support,
             double face_reach, int width, int height, Prepared<K>& p, const typename K::Footprint& fp) {
  p.splat = &s;
  p.exact = p.depth = p.clip = false;
  p.e2x = 0, p.e2y = 1, p.h2 = 0, p.scale = 1, p.det = 1, p.n = 0;
  Mat2 j;
  j << s.j11, s.j12, s.j21, s.j22;
  p.fp = fp;
  const Vec2 h = kernel.half_extent(p.fp);
  const Mat2 a = j.inverse();  // A = J^-1, pixels per texel
  Polygon poly = texture_support(kernel, j, h, support, p);
  Vec2 reach(0, 0);  // the polygon's bounding box, for the near plane's quick test
  for (int vi = 0; vi < poly.n; ++vi) reach = reach.cwiseMax(poly.v[vi].cwiseAbs());
  // The screen bounding box of the support: exactly through the face map where the whole
  // support lies in front of the camera, else through A = J^-1 (first order).
  ScreenBounds exact;
  bool mapped = s.face >= 0;
  if (mapped) {
    const FaceMap& m = maps[s.face];
    if (m.has_depth && m.near > 0 && !cut_at_near_plane(m, s, reach, poly)) {
      p.box = {0, 0, 0, 0};
      return;
    }
    mapped = map_support(m, s, poly, p, exact);
  }
  // The first-order box bounds it too: beyond the face, a grazing face's plane runs on towards
  // its horizon, where u(x) creeps so slowly that the exact map would paint long streaks from a
  // plane the surface has already left. Near the sample the two boxes agree.
  ScreenBounds first_order;
  for (int vi = 0; vi < poly.n; ++vi) {
    const Vec2 x = Vec2(s.x, s.y) + a * poly.v[vi];
    first_order.add(x.x(), x.y());
    if (!p.exact) p.qx[vi] = static_cast<float>(x.x()), p.qy[vi] = static_cast<float>(x.y());
  }
  if (!p.exact) p.n = poly.n;
  ScreenBounds box = first_order;
  if (mapped)
    box = {std::max(exact.x0, first_order.x0), std::max(exact.y0, first_order.y0),
           std::min(exact.x1, first_order.x1), std::min(exact.y1, first_order.y1)};
  p.box = {first_pixel(box.x0), first_pixel(box.y0), end_pixel(box.x1), end_pixel(box.y1)};
  keep_spans(p, box);
  p.det = std::abs(j.determinant());
  // Cut to the face's image grown by the kernel's reach: its box to the grown bounding box,
  // its rows to the grown triangle (cut_span) where a corner of the box lies outside it. A cut
  // splat that is also clipped has its mass measured over what it keeps, as any clip's: over
  // the whole support it would evaluate a sliver's hundreds of pixels for the weight of a few.
  p.cut = false;
  bool cut = false;
  Box near_face = p.box;
  if (s.face >= 0 && maps[s.face].has_image) {
    const FaceMap& m = maps[s.face];
    near_face = {first_pixel(m.x0 - face_reach), first_pixel(m.y0 - face_reach), end_pixel(m.x1 + face_reach),
                 end_pixel(m.y1 + face_reach)};
    cut = near_face.x0 > p.box.x0 || near_face.y0 > p.box.y0 || near_face.x1 < p.box.x1 ||
          near_face.y1 < p.box.y1;
    for (int e = 0; e < 3; ++e) {
      p.edge[e][0] = static_cast<float>(m.edge[e][0]), p.edge[e][1] = static_cast<float>(m.edge[e][1]);
      p.edge[e][2] = static_cast<float>(m.edge[e][2] + face_reach);
      for (const double x : {p.box.x0 + 0.5, p.box.x1 - 0.5})
        for (const double y : {p.box.y0 + 0.5, p.box.y1 - 0.5})
          cut |= m.edge[e][0] * x + m.edge[e][1] * y + m.edge[e][2] + face_reach < 0;
    }
  }
  if (cut) {
    p.cut = true;
    p.box = {std::max(p.box.x0, near_face.x0), std::max(p.box.y0, near_face.y0),
             std::min(p.box.x1, near_face.x1), std::min(p.box.y1, near_face.y1)};
  }
  if (p.clip) p.scale = clipped_scale(kernel, p, width, height);
}

// What a tile's splatting counts, summed over the tiles when the splatter finishes.
struct TileCounts {
  uint64_t evaluations = 0, clipped = 0, out_of_view = 0, cut_to_face = 0;
};

// Adds the prepared splat's part in the tile to the sums.
template <class K>
void splat_one(const K& kernel, const Prepared<K>& p, const Sums& sums, const Tile& tile,
               const SplatOptions& o, TileCounts& counts) {
  const float tol = static_cast<float>(o.depth_tolerance);
  const bool depth_test = o.visibility == Visibility::mesh_depth || o.visibility == Visibility::coverage;
  const Splat& s = *p.splat;
  const int x0 = std::max(p.box.x0, tile.x0), x1 = std::min(p.box.x1, tile.x1);
  const int y0 = std::max(p.box.y0, tile.y0), y1 = std::min(p.box.y1, tile.y1);
  const int bw = x1 - x0, bh = y1 - y0;
  if (bw <= 0 || bh <= 0) return;
  // Pass 1: the weights (and inverse depths) of the support's part in this tile: the pixel
  // centers of all its rows, then their offsets in one vectorized loop (an offset off the
  // support is made far, where every kernel is zero), then the kernel's table lookups in one
  // call. A minified splat's rows are a few pixels long, too short for a loop each.
  constexpr int kMost = kTile * kTile + kLanes;  // the last row's batch may run past the tile
  float dx[kMost], dy[kMost], ds[kMost], dt[kMost], weight[kMost], depth[kMost];
  int16_t row_a[kTile], row_b[kTile];
  int k = 0;
  for (int r = 0; r < bh; ++r) row_a[r] = row_b[r] = 0;
  for_each_span(p, x0, x1, y0, y1, [&](int py, int xa, int xb) {
    row_a[py - y0] = static_cast<int16_t>(xa), row_b[py - y0] = static_cast<int16_t>(xb);
    row_centers(s, xa, py, xb - xa, dx + k, dy + k);
    k += xb - xa;
  });
  offsets(p, s, dx, dy, k, ds, dt, depth);
  offset_weights(kernel, p, ds, dt, weight, k);
  counts.evaluations += k;
  double sum = 0;
  if (!(p.scale > 0))
    for (int m = 0; m < k; ++m) sum += weight[m];
  const float scale = (p.scale > 0 ? p.scale : clip_scale(sum, p.det)) * s.share;
  // Pass 2: the sums, a block of a row at a time (add_rows); the fuzzy z-buffer's pixel by pixel.
  float* __restrict zbuf = sums.z;
  SplatAdd add{s.color.r, s.color.g, s.color.b, s.color.a, s.nx, s.ny, s.nz};
  add.depth_test = depth_test, add.coverage = o.visibility == Visibility::coverage, add.tol = tol;
  if (!zbuf) return add_rows(sums, {y0, bh, row_a, row_b, weight, depth}, scale, add);
  k = 0;
  for (int py = y0; py < y1; ++py) {
    for (int px = row_a[py - y0]; px < row_b[py - y0]; ++px, ++k) {
      const float w = weight[k] * scale;
      if (w == 0.0f) continue;
      const float d = depth[k];
      if (d > 0) {
        // an epsilon z-buffer (Zwicker et al. 2001), in this tile's fixed order
        float& z = zbuf[sums.index(px, py)];
        if (d < z * (1 - tol)) {
          clear_pixel(sums, px, py);
          z = d;
        } else if (d > z * (1 + tol)) {
          continue;
        }
        z = std::min(z, d);
      }
      add_pixel(sums, px, py, w, d, add);
    }
  }
}

// The tile's splats in their global order: the batch's prepared ones from their slots, the
// deferred ones prepared here.
template <class K>
void splat_tile(const K& kernel, const Rough<K>* rough, const Prepared<K>* prepared, const uint32_t* first,
                const uint32_t* last, const std::vector<FaceMap>& maps, SplatSupport support,
                double face_reach, int width, int height, const Sums& sums, const Tile& tile,
                const SplatOptions& o, TileCounts& tile_counts) {
  // Counted here and stored once: the tiles' counts share cache lines, and a store per splat
  // into a line the other thread's tile was also storing into cost a miss each time.
  TileCounts counts = tile_counts;
  Prepared<K> local;
  for (const uint32_t* it = first; it != last; ++it) {
    const Rough<K>& r = rough[*it];
    if (!r.deferred) {
      splat_one(kernel, prepared[*it], sums, tile, o, counts);
      continue;
    }
    prepare(kernel, *r.splat, maps, support, face_reach, width, height, local, r.fp);
    counts.clipped += local.clip;
    counts.cut_to_face += local.cut;
    const Box& b = local.box;
    if (std::min(b.x1, width) <= std::max(b.x0, 0) || std::min(b.y1, height) <= std::max(b.y0, 0))
      ++counts.out_of_view;
    splat_one(kernel, local, sums, tile, o, counts);
  }
  tile_counts = counts;
}

}  // namespace

bool is_splattable(const Filter& f) {
  return visit_kernel_filter(f, [](const auto&) {});
}

void require_splattable(const Filter& filter, const std::string& spec, const std::string& where) {
  if (!is_splattable(filter))
    usage_error(where, "'{}' is backward only; forward mapping splats {}", spec, kernel_names_in_words());
}

double splat_max_footprint(const Filter& f) {
  double m = 0;
  if (!visit_kernel_filter(f, [&](const auto& kf) { m = kf.max_footprint(); }))
    throw std::logic_error("not a splattable filter: " + f.to_string());
  return m > 0 && m < 1e29 ? m : 1e29;  // tent and box have no budget (1e30)
}

struct Splatter::Impl {
  virtual ~Impl() = default;
  virtual void add(std::span<const std::span<const Splat>> parts) = 0;

  Impl(const std::vector<FaceMap>& maps, const std::vector<float>& visible_depth, int width, int height,
       const SplatOptions& o)
      : maps(maps),
        visible_depth(visible_depth),
        width(width),
        height(height),
        o(o),
        tiles(make_tiles(width, height, kTile)),
        tiles_x((width + kTile - 1) / kTile),
        tiles_y((height + kTile - 1) / kTile),
        counts(tiles.size()) {
    // The sums start at zero; their 40 B a pixel are faulted in on every thread first.
    const size_t n = static_cast<size_t>(width) * height;
    r.color = Image(width, height, Image::Uninitialized{});
    in_arena(o.threads, [&] {
      tbb::parallel_for(0, height, [&](int y) { std::fill_n(r.color.row(y), width, Rgba{}); });
    });
    assign_touched(r.weight, n, 0.0f, o.threads);
    assign_touched(r.count, n, 0u, o.threads);
    assign_touched(r.normal, n, Vec3f(Vec3f::Zero()), o.threads);
    assign_touched(r.depth, n, 0.0f, o.threads);
    if (o.visibility == Visibility::fuzzy)
      assign_touched(z, n, std::numeric_limits<float>::infinity(), o.threads);
  }

  // The color image's and the normals' bytes hold the blocked sums until finish().
  Sums sums() {
    return {reinterpret_cast<float*>(r.color.data()),
            r.weight.data(),
            r.count.data(),
            r.normal.data()->data(),
            r.depth.data(),
            z.empty() ? nullptr : z.data(),
            visible_depth.data(),
            width};
  }

  // Calls f(t) for every tile the pixel box meets; false if it meets none (out of view).
  template <class F>
  bool for_each_tile(const Box& b, F&& f) const {
    const int x0 = std::max(b.x0, 0), x1 = std::min(b.x1, width), y0 = std::max(b.y0, 0),
              y1 = std::min(b.y1, height);
    if (x1 <= x0 || y1 <= y0) return false;
    for (int ty = y0 / kTile; ty <= (y1 - 1) / kTile && ty < tiles_y; ++ty)
      for (int tx = x0 / kTile; tx <= (x1 - 1) / kTile && tx < tiles_x; ++tx) f(ty * tiles_x + tx);
    return true;
  }

  // One batch's binning: tile t's splats are index[start[t] .. start[t + 1]), in splat order,
  // so each tile's list is in global order; `active` lists the tiles that got any.
  struct Bins {
    std::vector<uint32_t> start, fill, active;
    std::vector<uint32_t, HugePageAllocator<uint32_t>> index;
  };

  // Count, then fill one flat array.
  template <class R>
  void bin(const R& rough, Bins& b) {
    b.start.assign(tiles.size() + 1, 0);
    for (const auto& p : rough) {
      r.clipped += p.clip, r.cut_to_face += p.cut;
      if (!for_each_tile(p.box, [&](int t) { ++b.start[t + 1]; })) ++r.out_of_view;
    }
    b.active.clear();
    for (size_t t = 0; t < tiles.size(); ++t) {
      if (b.start[t + 1] > 0) b.active.push_back(static_cast<uint32_t>(t));
      b.start[t + 1] += b.start[t];
    }
    b.index.resize(b.start.back());
    b.fill.assign(b.start.begin(), b.start.end() - 1);
    for (uint32_t i = 0; i < rough.size(); ++i)
      for_each_tile(rough[i].box, [&](int t) { b.index[b.fill[t]++] = i; });
    // The busiest tiles first, so the batch does not end on one thread with a long tile while
    // the other waits (the order of the tiles changes no sum: each takes its splats in order).
    std::stable_sort(b.active.begin(), b.active.end(), [&](uint32_t s, uint32_t t) {
      return b.start[s + 1] - b.start[s] > b.start[t + 1] - b.start[t];
    });
  }

  SplatResult finish(const Rgba& background);

  const std::vector<FaceMap>& maps;
  const std::vector<float>& visible_depth;
  const int width, height;
  const SplatOptions o;
  const std::vector<Tile> tiles;
  const int tiles_x, tiles_y;
  SplatResult r;
  std::vector<float> z;
  std::vector<TileCounts> counts;
};

namespace {

template <class K>
struct KernelSplatter final : Splatter::Impl {
  KernelSplatter(const K& kernel, const std::vector<FaceMap>& maps, const std::vector<float>& visible_depth,
                 int width, int height, const SplatOptions& o)
      : Impl(maps, visible_depth, width, height, o), kernel(kernel), face_reach(reach_past_face(kernel)) {}

  // How far past its face's image a splat may reach, in pixels: three times the kernel's reach
  // at a unit footprint, plus a pixel. A texel of the level of detail spans at most 3 px along
  // its longest axis with a share of its point's weight above a third (texel_level: a level-0
  // texel of the magnified ramp), and a minified one's kernel reaches its unit reach in pixels,
  // so only supports that reach farther, the streaks of sliver UVs, are cut.
  static double reach_past_face(const K& kernel) {
    return 3 * kernel.half_extent(kernel.footprint(Mat2::Identity())).maxCoeff() + 1;
  }

  // Splats go through in batches of at most kBatch, two in flight: while the tiles splat one
  // batch, the next is prepared, so the threads stay busy when a batch lands on few tiles (a
  // receding plane's far rows: thousands of texels in a handful of tiles). Batches are
  // splatted one after another, so each tile still takes its splats in global order.
  static constexpr size_t kBatch = 1 << 12;

  struct Batch {
    std::vector<std::span<const Splat>> parts;
  };

  void add(std::span<const std::span<const Splat>> parts) override {
    // Cut the parts into batches.
    size_t count = 0, in_batch = 0;
    auto next = [&]() -> Batch& {
      if (count == batches.size()) batches.emplace_back();
      Batch& b = batches[count++];
      b.parts.clear();
      return b;
    };
    Batch* current = nullptr;
    for (std::span<const Splat> part : parts)
      while (!part.empty()) {
        if (!current || in_batch == kBatch) current = &next(), in_batch = 0;
        const size_t take = std::min(part.size(), kBatch - in_batch);
        current->parts.push_back(part.first(take));
        part = part.subspan(take), in_batch += take;
      }
    if (count == 0) return;
    // Two buffers of prepared splats: batch i is prepared into buffer i % 2.
    auto prepare_batch = [&](Batch& b, Buffer& buffer) {
      size_t n = 0;
      for (const auto& part : b.parts) n += part.size();
      buffer.prepared.resize(n);
      buffer.rough.resize(n);
      tbb::task_group g;
      size_t base = 0;
      for (const auto& part : b.parts) {
        g.run([&, part, base] {
          tbb::parallel_for(tbb::blocked_range<size_t>(0, part.size(), 1024), [&](const auto& range) {
            for (size_t i = range.begin(); i != range.end(); ++i)
              rough_or_prepare(part[i], buffer.rough[base + i], buffer.prepared[base + i]);
          });
        });
        base += part.size();
      }
      g.wait();
    };
    const Sums s = sums();
    auto splat_batch = [&](const Buffer& buffer) {
      const Bins& b = buffer.bins;
      tbb::parallel_for(
          tbb::blocked_range<size_t>(0, b.active.size(), 1),
          [&](const auto& range) {
            for (size_t a = range.begin(); a != range.end(); ++a) {
              const uint32_t t = b.active[a];
              splat_tile(kernel, buffer.rough.data(), buffer.prepared.data(), b.index.data() + b.start[t],
                         b.index.data() + b.start[t + 1], maps, o.support, face_reach, width, height, s,
                         tiles[t], o, counts[t]);
            }
          },
          tbb::simple_partitioner());
    };
    in_arena(o.threads, [&] {
      prepare_batch(batches[0], buffers[0]);
      bin(buffers[0].rough, buffers[0].bins);
      for (size_t i = 1; i <= count; ++i) {
        tbb::task_group g;
        if (i < count)  // the binning's counters are touched by this task alone
          g.run([&] {
            prepare_batch(batches[i], buffers[i % 2]);
            bin(buffers[i % 2].rough, buffers[i % 2].bins);
          });
        splat_batch(buffers[(i - 1) % 2]);
        g.wait();
      }
    });
  }

  // A splat meeting one tile is deferred to it; any other is prepared into its slot now.
  void rough_or_prepare(const Splat& s, Rough<K>& rough, Prepared<K>& slot) const {
    rough.splat = &s;
    rough.deferred = false;
    Box b;
    if (rough_box(kernel, s, rough.fp, b)) {
      const int x0 = std::max(b.x0, 0), x1 = std::min(b.x1, width), y0 = std::max(b.y0, 0),
                y1 = std::min(b.y1, height);
      if (x1 <= x0 || y1 <= y0) {  // out of view: its prepared box would be too
        rough.box = {0, 0, 0, 0}, rough.clip = rough.cut = false;
        return;
      }
      if (x0 / kTile == (x1 - 1) / kTile && y0 / kTile == (y1 - 1) / kTile) {
        rough.box = {x0, y0, x1, y1}, rough.deferred = true, rough.clip = rough.cut = false;
        return;
      }
    }
    prepare(kernel, s, maps, o.support, face_reach, width, height, slot, rough.fp);
    rough.box = slot.box, rough.clip = slot.clip, rough.cut = slot.cut;
  }

  struct Buffer {
    std::vector<Prepared<K>, HugePageAllocator<Prepared<K>>> prepared;
    std::vector<Rough<K>> rough;
    Bins bins;
  };

  const K kernel;
  const double face_reach;
  std::vector<Batch> batches;  ///< reused by every add(), as are the buffers
  Buffer buffers[2];
};

}  // namespace

SplatResult Splatter::Impl::finish(const Rgba& background) {
  std::vector<uint64_t> guarded(height, 0);
  assign_touched(r.guarded_mask, static_cast<size_t>(width) * height, uint8_t{0}, o.threads);
  in_arena(o.threads, [&] {
    tbb::parallel_for(0, height, [&](int y) {
      // The sums' rows back into pixels (Sums: blocked while the splats came in).
      thread_local std::vector<float> scratch;
      scratch.resize(4 * static_cast<size_t>(width));
      unblock_row(reinterpret_cast<float*>(r.color.row(y)), width, 4, scratch.data());
      unblock_row(r.normal[static_cast<size_t>(y) * width].data(), width, 3, scratch.data());
      for (int x = 0; x < width; ++x) {
        const size_t i = static_cast<size_t>(y) * width + x;
        const Rgba wc = r.color.at(x, y);
        const float w = r.weight[i];
        Vec3f& n = r.normal[i];
        n = n.norm() > 0 ? Vec3f(n.normalized()) : Vec3f::Zero();
        r.depth[i] = w > 0 && r.depth[i] > 0 ? r.depth[i] / w : std::numeric_limits<float>::infinity();
        Rgba c = background;
        c.a = 0;
        if (r.count[i] > 0) {
          const bool divide = std::abs(w) >= o.min_weight;
          if (!divide) ++guarded[y], r.guarded_mask[i] = 1;
          Rgba normalized{};
          if (divide) normalized = {wc.r / w, wc.g / w, wc.b / w, 1.0f};
          switch (o.normalization) {
            case Normalization::normalize:
              if (divide) c = normalized;
              break;
            case Normalization::none:
              c = {wc.r, wc.g, wc.b, std::clamp(w, 0.0f, 1.0f)};
              break;
            case Normalization::alpha: {
              const float alpha = std::clamp(w, 0.0f, 1.0f);
              if (divide)
                c = {alpha * normalized.r + (1 - alpha) * background.r,
                     alpha * normalized.g + (1 - alpha) * background.g,
                     alpha * normalized.b + (1 - alpha) * background.b, alpha};
              break;
            }
          }
        }
        r.color.at(x, y) = c;
      }
    });
  });
  for (uint64_t g : guarded) r.guarded += g;
  for (const TileCounts& c : counts)
    r.kernel_evaluations += c.evaluations, r.clipped += c.clipped, r.out_of_view += c.out_of_view,
        r.cut_to_face += c.cut_to_face;
  return std::move(r);
}

Splatter::Splatter(const Filter& filter, const std::vector<FaceMap>& maps,
                   const std::vector<float>& visible_depth, int width, int height,
                   const SplatOptions& options) {
  if (!visit_kernel_filter(filter, [&](const auto& kf) {
        using K = std::decay_t<decltype(kf.kernel())>;
        m_impl =
            std::make_unique<KernelSplatter<K>>(kf.kernel(), maps, visible_depth, width, height, options);
      }))
    throw std::logic_error("not a splattable filter: " + filter.to_string());
}

Splatter::~Splatter() = default;

void Splatter::add(std::span<const std::span<const Splat>> parts) {
  m_impl->add(parts);
}

void Splatter::add(const SplatList& splats) {
  const std::span<const Splat> part(splats.data(), splats.size());
  m_impl->add({&part, 1});
}

SplatResult Splatter::finish(const Rgba& background) {
  return m_impl->finish(background);
}

SplatResult splat_all(const Filter& filter, const SplatList& splats, const std::vector<FaceMap>& maps,
                      const std::vector<float>& visible_depth, int width, int height, const Rgba& background,
                      const SplatOptions& o) {
  Splatter s(filter, maps, visible_depth, width, height, o);
  s.add(splats);
  return s.finish(background);
}

}  // namespace splat
