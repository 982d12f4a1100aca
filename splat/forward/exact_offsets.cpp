#include "splat/forward/exact_offsets.hpp"

#include <cmath>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace splat {

void exact_offsets_portable(const ExactMap& map, const float* __restrict dx, const float* __restrict dy,
                            int n, float far, float* __restrict ds, float* __restrict dt,
                            float* __restrict depth) {
  // Everything in locals, so the compiler knows the stores cannot change it and vectorizes.
  const float rs0 = map.rs[0], rt0 = map.rt[0], rw0 = map.rw[0], rs1 = map.rs[1], rt1 = map.rt[1],
              rw1 = map.rw[1];
  const float rs2 = map.rs[2], rt2 = map.rt[2], rw2 = map.rw[2];
  const float e2x = map.e2x, e2y = map.e2y, h2 = map.h2;
  const bool has_depth = map.depth;
  for (int m = 0; m < n; ++m) {
    const float x = dx[m], y = dy[m];
    const float w = rw0 * x + rw1 * y + rw2;
    const float iw = 1 / w;
    const float a = (rs0 * x + rs1 * y + rs2) * iw;
    const float b = (rt0 * x + rt1 * y + rt2) * iw;
    const bool in = (w > 0) & (std::abs(a * e2x + b * e2y) <= h2);  // no branch: vectorized
    ds[m] = in ? a : far, dt[m] = in ? b : far;
    depth[m] = has_depth & (w > 0) ? iw : 0;
  }
}

namespace {

#if defined(__x86_64__)
__attribute__((target("avx2"))) void exact_offsets_avx2(const ExactMap& map, const float* __restrict dx,
                                                        const float* __restrict dy, int n, float far,
                                                        float* __restrict ds, float* __restrict dt,
                                                        float* __restrict depth) {
  const __m256 rs0 = _mm256_set1_ps(map.rs[0]), rs1 = _mm256_set1_ps(map.rs[1]),
               rs2 = _mm256_set1_ps(map.rs[2]);
  const __m256 rt0 = _mm256_set1_ps(map.rt[0]), rt1 = _mm256_set1_ps(map.rt[1]),
               rt2 = _mm256_set1_ps(map.rt[2]);
  const __m256 rw0 = _mm256_set1_ps(map.rw[0]), rw1 = _mm256_set1_ps(map.rw[1]),
               rw2 = _mm256_set1_ps(map.rw[2]);
  const __m256 e2x = _mm256_set1_ps(map.e2x), e2y = _mm256_set1_ps(map.e2y), h2 = _mm256_set1_ps(map.h2);
  const __m256 one = _mm256_set1_ps(1.0f), zero = _mm256_setzero_ps(), vfar = _mm256_set1_ps(far);
  const __m256 abs_mask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
  const __m256 has_depth = _mm256_castsi256_ps(_mm256_set1_epi32(map.depth ? -1 : 0));
  for (int m = 0; m < n; m += 8) {
    const __m256 x = _mm256_loadu_ps(dx + m), y = _mm256_loadu_ps(dy + m);
    // The portable loop's operations in its order: (r0 x + r1 y) + r2, then times 1 / w.
    const __m256 w = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(rw0, x), _mm256_mul_ps(rw1, y)), rw2);
    const __m256 iw = _mm256_div_ps(one, w);
    const __m256 a =
        _mm256_mul_ps(_mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(rs0, x), _mm256_mul_ps(rs1, y)), rs2), iw);
    const __m256 b =
        _mm256_mul_ps(_mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(rt0, x), _mm256_mul_ps(rt1, y)), rt2), iw);
    const __m256 front = _mm256_cmp_ps(w, zero, _CMP_GT_OQ);
    const __m256 across =
        _mm256_and_ps(_mm256_add_ps(_mm256_mul_ps(a, e2x), _mm256_mul_ps(b, e2y)), abs_mask);
    const __m256 in = _mm256_and_ps(front, _mm256_cmp_ps(across, h2, _CMP_LE_OQ));
    _mm256_storeu_ps(ds + m, _mm256_blendv_ps(vfar, a, in));
    _mm256_storeu_ps(dt + m, _mm256_blendv_ps(vfar, b, in));
    _mm256_storeu_ps(depth + m, _mm256_and_ps(iw, _mm256_and_ps(front, has_depth)));
  }
}
#endif

}  // namespace

#if defined(__x86_64__)
const CpuDispatch<ExactOffsetsFn> exact_offsets_builds(exact_offsets_portable, Isa::avx2, exact_offsets_avx2);
#else
const CpuDispatch<ExactOffsetsFn> exact_offsets_builds(exact_offsets_portable, Isa::portable,
                                                       exact_offsets_portable);
#endif

}  // namespace splat
