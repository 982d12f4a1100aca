#include "core/image/block_sum.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace splat {

namespace {

V4 weighted_block_sum_portable(const float* ws, V4* w4, const float* wt, const Rgba* first, size_t stride,
                               int n, int rows) {
  for (int i = 0; i < n; ++i) w4[i] = V4::splat(ws[i]);
  V4 acc = V4::zero();
  for (int j = 0; j < rows; ++j)
    if (wt[j] != 0.0f) acc = acc + V4::splat(wt[j]) * weighted_row_sum(w4, first + j * stride, n);
  return acc;
}

#if defined(__x86_64__)
// The column weights of texel pair p, (ws[2p] x 4, ws[2p + 1] x 4): the pair's texels lie side by
// side in one register.
__attribute__((target("avx"))) inline __m256 pair_weights(const float* ws, int p) {
  return _mm256_set_m128(_mm_set1_ps(ws[2 * p + 1]), _mm_set1_ps(ws[2 * p]));
}

// The pairs' weights: P in registers (P known at compile time), or, for P < 0, n / 2 of them in
// memory, broadcast once for all rows.
template <int P>
struct PairWeights {
  __m256 w[P > 0 ? P : 1];
  const __m256* at;
  __attribute__((target("avx"))) PairWeights(const float* ws, V4* scratch, int n) {
    if constexpr (P >= 0) {
#pragma GCC unroll 4
      for (int p = 0; p < P; ++p) w[p] = pair_weights(ws, p);
      at = w;
    } else {
      __m256* out = reinterpret_cast<__m256*>(scratch);  // V4 pairs: 32 bytes each, 16-aligned
      for (int p = 0; p < n / 2; ++p)
        _mm256_storeu_ps(reinterpret_cast<float*>(out + p), pair_weights(ws, p));
      at = out;
    }
  }
  __attribute__((target("avx"))) __m256 operator[](int p) const {
    if constexpr (P >= 0)
      return w[p];
    else
      return _mm256_loadu_ps(reinterpret_cast<const float*>(at + p));
  }
};

// One row's sum of the n texels from row: the register's low half accumulates weighted_row_sum's
// a0 (even texels), the high half its a1 (odd texels); an odd last texel goes to a0, then
// a0 + a1. Two rows a pass share each weight.
__attribute__((target("avx"))) inline __m128 row_total(__m256 a, __m128 last_w, const Rgba* row, int n) {
  __m128 a0 = _mm256_castps256_ps128(a);
  const __m128 a1 = _mm256_extractf128_ps(a, 1);
  if (n % 2) a0 = _mm_add_ps(a0, _mm_mul_ps(last_w, _mm_load_ps(&row[n - 1].r)));
  return _mm_add_ps(a0, a1);
}

template <int P>
__attribute__((target("avx"))) inline __m256 row_pairs(const PairWeights<P>& w, const Rgba* row, int pairs) {
  __m256 a = _mm256_setzero_ps();
#pragma GCC unroll 4
  for (int p = 0; p < pairs; ++p) a = _mm256_add_ps(a, _mm256_mul_ps(w[p], _mm256_loadu_ps(&row[2 * p].r)));
  return a;
}

// P pairs known at compile time (0 to 4: unrolled, with the weights in registers, as a small
// footprint's rows are too short for a loop's control to pay: radius 3 at one texel is three
// pairs), or any number for P < 0.
template <int P>
__attribute__((target("avx"))) V4 block_sum_pairs(const float* ws, V4* scratch, const float* wt,
                                                  const Rgba* first, size_t stride, int n, int rows) {
  const PairWeights<P> w(ws, scratch, n);
  const int pairs = P >= 0 ? P : n / 2;
  const __m128 last_w = n % 2 ? _mm_set1_ps(ws[n - 1]) : _mm_setzero_ps();
  __m128 acc = _mm_setzero_ps();
  auto add_row = [&](float weight, __m128 total) {
    acc = _mm_add_ps(acc, _mm_mul_ps(_mm_set1_ps(weight), total));
  };
  int j = 0;
  for (; j + 1 < rows; j += 2) {
    const Rgba* r0 = first + j * stride;
    const Rgba* r1 = r0 + stride;
    if (wt[j] == 0.0f || wt[j + 1] == 0.0f) {  // rare (sinc zeros on texel centers): one by one
      if (wt[j] != 0.0f) add_row(wt[j], row_total(row_pairs(w, r0, pairs), last_w, r0, n));
      if (wt[j + 1] != 0.0f) add_row(wt[j + 1], row_total(row_pairs(w, r1, pairs), last_w, r1, n));
      continue;
    }
    __m256 a = _mm256_setzero_ps(), b = _mm256_setzero_ps();
#pragma GCC unroll 4
    for (int p = 0; p < pairs; ++p) {
      const __m256 wp = w[p];
      a = _mm256_add_ps(a, _mm256_mul_ps(wp, _mm256_loadu_ps(&r0[2 * p].r)));
      b = _mm256_add_ps(b, _mm256_mul_ps(wp, _mm256_loadu_ps(&r1[2 * p].r)));
    }
    add_row(wt[j], row_total(a, last_w, r0, n));
    add_row(wt[j + 1], row_total(b, last_w, r1, n));
  }
  if (j < rows && wt[j] != 0.0f)
    add_row(wt[j], row_total(row_pairs(w, first + j * stride, pairs), last_w, first + j * stride, n));
  V4 out;
  out.v = acc;
  return out;
}

__attribute__((target("avx"))) V4 weighted_block_sum_avx(const float* ws, V4* scratch, const float* wt,
                                                         const Rgba* first, size_t stride, int n, int rows) {
  switch (n / 2) {
    case 0:
      return block_sum_pairs<0>(ws, scratch, wt, first, stride, n, rows);
    case 1:
      return block_sum_pairs<1>(ws, scratch, wt, first, stride, n, rows);
    case 2:
      return block_sum_pairs<2>(ws, scratch, wt, first, stride, n, rows);
    case 3:
      return block_sum_pairs<3>(ws, scratch, wt, first, stride, n, rows);
    case 4:
      return block_sum_pairs<4>(ws, scratch, wt, first, stride, n, rows);
    default:
      return block_sum_pairs<-1>(ws, scratch, wt, first, stride, n, rows);
  }
}
#endif

}  // namespace

const CpuDispatch<BlockSumFn> weighted_block_sum_builds(weighted_block_sum_portable,
#if defined(__x86_64__)
                                                        Isa::avx, weighted_block_sum_avx
#else
                                                        Isa::portable, weighted_block_sum_portable
#endif
);

}  // namespace splat
