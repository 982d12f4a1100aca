#include "block_sum.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "cpu_features.hpp"

namespace splat {

namespace {

V4 block_sum_sse(const V4* w4, const float* wt, const Rgba* first, size_t stride, int n, int rows) {
  V4 acc = V4::zero();
  for (int j = 0; j < rows; ++j)
    if (wt[j] != 0.0f) acc = acc + V4::splat(wt[j]) * weighted_row_sum(w4, first + j * stride, n);
  return acc;
}

#if defined(__x86_64__)
// One row's sum: the register's low half is weighted_row_sum's a0 (even texels), the high half
// its a1 (odd texels); an odd last texel goes to a0, then a0 + a1.
__attribute__((target("avx"))) inline __m128 row_total(__m256 a, const V4* w4, const Rgba* row, int n) {
  __m128 a0 = _mm256_castps256_ps128(a);
  const __m128 a1 = _mm256_extractf128_ps(a, 1);
  if (n % 2) a0 = _mm_add_ps(a0, _mm_mul_ps(w4[n - 1].v, _mm_load_ps(&row[n - 1].r)));
  return _mm_add_ps(a0, a1);
}

__attribute__((target("avx"))) inline __m128 row_sum(const V4* w4, const Rgba* row, int n) {
  const float* w = reinterpret_cast<const float*>(w4);
  __m256 a = _mm256_setzero_ps();
  for (int p = 0; p < n / 2; ++p)
    a = _mm256_add_ps(a, _mm256_mul_ps(_mm256_loadu_ps(w + 8 * p), _mm256_loadu_ps(&row[2 * p].r)));
  return row_total(a, w4, row, n);
}

// Two rows' sums in one pass, for P pairs of texels known at compile time: unrolled, as the
// loop's control cost as much as its arithmetic on the short rows of a small footprint (radius 3
// at one texel: three pairs).
template <int P>
__attribute__((target("avx"))) inline void two_rows(const float* w, const Rgba* r0, const Rgba* r1, __m256& a,
                                                    __m256& b) {
  a = _mm256_setzero_ps(), b = _mm256_setzero_ps();
#pragma GCC unroll 4
  for (int p = 0; p < P; ++p) {
    const __m256 wp = _mm256_loadu_ps(w + 8 * p);
    a = _mm256_add_ps(a, _mm256_mul_ps(wp, _mm256_loadu_ps(&r0[2 * p].r)));
    b = _mm256_add_ps(b, _mm256_mul_ps(wp, _mm256_loadu_ps(&r1[2 * p].r)));
  }
}

__attribute__((target("avx"))) V4 block_sum_avx(const V4* w4, const float* wt, const Rgba* first,
                                                size_t stride, int n, int rows) {
  const float* w = reinterpret_cast<const float*>(w4);
  __m128 acc = _mm_setzero_ps();
  auto add_row = [&](float weight, __m128 total) {
    acc = _mm_add_ps(acc, _mm_mul_ps(_mm_set1_ps(weight), total));
  };
  int j = 0;
  for (; j + 1 < rows; j += 2) {
    const Rgba* r0 = first + j * stride;
    const Rgba* r1 = r0 + stride;
    if (wt[j] == 0.0f || wt[j + 1] == 0.0f) {  // rare (sinc zeros on texel centers): one by one
      if (wt[j] != 0.0f) add_row(wt[j], row_sum(w4, r0, n));
      if (wt[j + 1] != 0.0f) add_row(wt[j + 1], row_sum(w4, r1, n));
      continue;
    }
    // Two rows a pass: each weight load serves both.
    __m256 a, b;
    switch (n / 2) {
      case 0:
        two_rows<0>(w, r0, r1, a, b);
        break;
      case 1:
        two_rows<1>(w, r0, r1, a, b);
        break;
      case 2:
        two_rows<2>(w, r0, r1, a, b);
        break;
      case 3:
        two_rows<3>(w, r0, r1, a, b);
        break;
      case 4:
        two_rows<4>(w, r0, r1, a, b);
        break;
      default:
        a = _mm256_setzero_ps(), b = _mm256_setzero_ps();
        for (int p = 0; p < n / 2; ++p) {
          const __m256 wp = _mm256_loadu_ps(w + 8 * p);
          a = _mm256_add_ps(a, _mm256_mul_ps(wp, _mm256_loadu_ps(&r0[2 * p].r)));
          b = _mm256_add_ps(b, _mm256_mul_ps(wp, _mm256_loadu_ps(&r1[2 * p].r)));
        }
    }
    add_row(wt[j], row_total(a, w4, r0, n));
    add_row(wt[j + 1], row_total(b, w4, r1, n));
  }
  if (j < rows && wt[j] != 0.0f) add_row(wt[j], row_sum(w4, first + j * stride, n));
  V4 out;
  out.v = acc;
  return out;
}
#endif

BlockSumFn pick() {
#if defined(__x86_64__)
  if (cpu_has_avx()) return block_sum_avx;
#endif
  return block_sum_sse;
}

}  // namespace

const BlockSumFn weighted_block_sum_build = pick();

V4 weighted_block_sum_sse2(const V4* w4, const float* wt, const Rgba* first, size_t stride, int n, int rows) {
  return block_sum_sse(w4, wt, first, stride, n, rows);
}

bool weighted_block_sum_uses_avx() {
  return weighted_block_sum_build != &block_sum_sse;
}

}  // namespace splat
