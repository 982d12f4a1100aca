#include "splat_sums.hpp"

#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace splat {

namespace {

// The depth test of DESIGN section 5: false where the splat's depth d is off the visible
// surface v, or where nothing is seen and splats are clipped to coverage.
inline bool passes(const SplatAdd& s, float d, const float* visible, size_t i) {
  if (!(d > 0) || !s.depth_test) return true;
  const float v = visible[i];
  return !(std::isfinite(v) ? std::abs(d - v) > s.tol * v : s.coverage);
}

}  // namespace

void add_span_scalar(const Sums& sums, size_t i, int n, const float* weight, const float* depth, float scale,
                     const SplatAdd& s) {
  for (int m = 0; m < n; ++m, ++i) {
    const float w = weight[m] * scale, d = depth[m];
    if (w != 0.0f && passes(s, d, sums.visible, i)) add_pixel(sums, i, w, d, s);
  }
}

#if defined(__SSE2__)

void add_span(const Sums& sums, size_t i, int n, const float* weight, const float* depth, float scale,
              const SplatAdd& s) {
  // Locals and restrict pointers: through the stores, GCC otherwise reloads every pointer.
  Rgba* __restrict wc = sums.wc + i;
  float* __restrict sw = sums.w + i;
  uint32_t* __restrict count = sums.count + i;
  float* __restrict wn = sums.wn[i].data();  // x y z, x y z, ...: 12 floats for 4 pixels
  float* __restrict wd = sums.wd + i;
  const float* __restrict visible = s.depth_test ? sums.visible + i : nullptr;  // none without a test
  const __m128 zero = _mm_setzero_ps(), vscale = _mm_set1_ps(scale), tol = _mm_set1_ps(s.tol);
  const __m128 inf = _mm_set1_ps(INFINITY);
  const __m128 abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
  const __m128 coverage = _mm_castsi128_ps(_mm_set1_epi32(s.coverage ? -1 : 0));
  const __m128 color = _mm_setr_ps(s.r, s.g, s.b, s.a);
  // The normal repeats every three lanes across the 12 floats of four pixels.
  const __m128 n0 = _mm_setr_ps(s.nx, s.ny, s.nz, s.nx), n1 = _mm_setr_ps(s.ny, s.nz, s.nx, s.ny),
               n2 = _mm_setr_ps(s.nz, s.nx, s.ny, s.nz);
  int m = 0;
  for (; m + 4 <= n; m += 4) {
    const __m128 w0 = _mm_mul_ps(_mm_loadu_ps(weight + m), vscale), d = _mm_loadu_ps(depth + m);
    __m128 keep = _mm_cmpneq_ps(w0, zero);  // NaN is kept, as the scalar w == 0 test keeps it
    if (s.depth_test) {
      const __m128 v = _mm_loadu_ps(visible + m);
      const __m128 finite = _mm_cmplt_ps(_mm_and_ps(v, abs_mask), inf);
      const __m128 off = _mm_cmpgt_ps(_mm_and_ps(_mm_sub_ps(d, v), abs_mask), _mm_mul_ps(tol, v));
      const __m128 fails = _mm_or_ps(_mm_and_ps(finite, off), _mm_andnot_ps(finite, coverage));
      keep = _mm_andnot_ps(_mm_and_ps(_mm_cmpgt_ps(d, zero), fails), keep);
    }
    if (_mm_movemask_ps(keep) == 0) continue;
    const __m128 w = _mm_and_ps(w0, keep);
    _mm_storeu_ps(sw + m, _mm_add_ps(_mm_loadu_ps(sw + m), w));
    _mm_storeu_ps(wd + m, _mm_add_ps(_mm_loadu_ps(wd + m), _mm_and_ps(_mm_mul_ps(w, d), keep)));
    const __m128i c = _mm_loadu_si128(reinterpret_cast<const __m128i*>(count + m));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(count + m), _mm_sub_epi32(c, _mm_castps_si128(keep)));
    // Each pixel's color: its weight and mask in all four lanes.
#define SPLAT_ADD_COLOR(j)                                                                              \
  _mm_storeu_ps(&wc[m + j].r,                                                                           \
                _mm_add_ps(_mm_loadu_ps(&wc[m + j].r),                                                  \
                           _mm_and_ps(_mm_mul_ps(_mm_shuffle_ps(w, w, _MM_SHUFFLE(j, j, j, j)), color), \
                                      _mm_shuffle_ps(keep, keep, _MM_SHUFFLE(j, j, j, j)))))
    SPLAT_ADD_COLOR(0);
    SPLAT_ADD_COLOR(1);
    SPLAT_ADD_COLOR(2);
    SPLAT_ADD_COLOR(3);
#undef SPLAT_ADD_COLOR
    // The normals: lanes (p0 p0 p0 p1), (p1 p1 p2 p2), (p2 p3 p3 p3).
    float* nq = wn + 3 * m;
    const __m128 w_0 = _mm_shuffle_ps(w, w, _MM_SHUFFLE(1, 0, 0, 0)),
                 w_1 = _mm_shuffle_ps(w, w, _MM_SHUFFLE(2, 2, 1, 1)),
                 w_2 = _mm_shuffle_ps(w, w, _MM_SHUFFLE(3, 3, 3, 2));
    const __m128 k_0 = _mm_shuffle_ps(keep, keep, _MM_SHUFFLE(1, 0, 0, 0)),
                 k_1 = _mm_shuffle_ps(keep, keep, _MM_SHUFFLE(2, 2, 1, 1)),
                 k_2 = _mm_shuffle_ps(keep, keep, _MM_SHUFFLE(3, 3, 3, 2));
    _mm_storeu_ps(nq, _mm_add_ps(_mm_loadu_ps(nq), _mm_and_ps(_mm_mul_ps(w_0, n0), k_0)));
    _mm_storeu_ps(nq + 4, _mm_add_ps(_mm_loadu_ps(nq + 4), _mm_and_ps(_mm_mul_ps(w_1, n1), k_1)));
    _mm_storeu_ps(nq + 8, _mm_add_ps(_mm_loadu_ps(nq + 8), _mm_and_ps(_mm_mul_ps(w_2, n2), k_2)));
  }
  if (m < n) add_span_scalar(sums, i + m, n - m, weight + m, depth + m, scale, s);
}

#else

void add_span(const Sums& sums, size_t i, int n, const float* weight, const float* depth, float scale,
              const SplatAdd& s) {
  add_span_scalar(sums, i, n, weight, depth, scale, s);
}

#endif

}  // namespace splat
