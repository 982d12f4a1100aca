#pragma once
/// The splatter's inner loops (docs/design.md section 5, step 4): a splat's texture offsets
/// du = u(x) - u_k at pixel centers through its face's exact map, and the kernel's weights there,
/// in whole batches of lanes; and a clipped splat's mass over the pixel lattice. Internal to the
/// splatter.

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "splat/forward/exact_offsets.hpp"
#include "splat/forward/splat_support.hpp"

namespace splat::splatting {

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

// sum w[m] for m < n, in double: four running sums (m mod 4), then (s0 + s1) + (s2 + s3), so the
// adds do not wait on one another. The float scale made from the double sum (clip_scale) rounds
// alike for either order unless the sums straddle a float's rounding boundary.
inline double lattice_sum(const float* w, int n) {
  double s[4] = {0, 0, 0, 0};
  int m = 0;
  for (; m + 4 <= n; m += 4)
    for (int l = 0; l < 4; ++l) s[l] += w[m + l];
  for (int l = 0; m < n; ++m, ++l) s[l] += w[m];
  return (s[0] + s[1]) + (s[2] + s[3]);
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
  // The rows' pixel centers gathered into chunks, each chunk's offsets and weights computed in
  // one call as the tiles compute theirs (a clipped splat's rows are a few pixels long).
  constexpr int kChunk = 512;
  constexpr int kMost = kChunk + kTile + kLanes;
  float dx[kMost], dy[kMost], ds[kMost], dt[kMost], weight[kMost], depth[kMost];
  double sum = 0;
  int k = 0;
  auto flush = [&] {
    offsets(p, *p.splat, dx, dy, k, ds, dt, depth);
    offset_weights(kernel, p, ds, dt, weight, k);
    sum += lattice_sum(weight, k);
    k = 0;
  };
  for_each_span(p, p.box.x0, p.box.x1, p.box.y0, p.box.y1, [&](int py, int xa, int xb) {
    for (int x = xa; x < xb; x += kTile) {
      const int n = std::min(kTile, xb - x);
      if (k + n > kChunk) flush();
      row_centers(*p.splat, x, py, n, dx + k, dy + k);
      k += n;
    }
  });
  if (k > 0) flush();
  return clip_scale(sum, p.det);
}

}  // namespace splat::splatting
