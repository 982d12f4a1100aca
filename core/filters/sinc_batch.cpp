#include "core/filters/sinc_batch.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "core/filters/kernel1d.hpp"

namespace splat {

namespace {

// WindowedSinc::operator() without its branch, in min and max only, which GCC vectorizes (a
// select it does not): the index is clamped to the last sample, so it stays in the table, and
// the value is multiplied by `keep`, 1 below table_end and 0 from there on, as the branch
// returns 0 (or -0: a zero weight either way). end - ax is at least a float step of end, about
// 1e-3, where it is positive, so times 1e30 it is past 1.
inline float lookup(const float* table, float end, float last, float x) {
  const float ax = std::abs(x) * WindowedSinc::kSamplesPerUnit;
  const float a = std::min(last, ax);  // NaN gives last: the index stays in the table
  const int i = static_cast<int>(a);
  const float f = a - static_cast<float>(i);
  const float v = table[i] + f * (table[i + 1] - table[i]);
  const float keep = std::min(1.0f, std::max(0.0f, (end - ax) * 1e30f));
  return v * keep;
}

// The portable builds: GCC vectorizes them for SSE2 (min, max, and the table reads one lane at
// a time).
void jsinc_weights_portable(const float* __restrict table, float table_end, float table_last, float inv_s,
                            float inv_t, const float* __restrict ds, const float* __restrict dt,
                            float* __restrict w, int n) {
  for (int m = 0; m < n; ++m)
    w[m] = lookup(table, table_end, table_last, ds[m] * inv_s) * inv_s *
           (lookup(table, table_end, table_last, dt[m] * inv_t) * inv_t);
}

void sinc_row_portable(const float* __restrict table, float table_end, float table_last, float d0, float inv,
                       float* __restrict w, int n) {
  for (int i = 0; i < n; ++i)
    w[i] = lookup(table, table_end, table_last, (d0 + static_cast<float>(i)) * inv) * inv;
}

#if defined(__x86_64__)

// lookup() for eight x at once. The two samples a lane interpolates, table[i] and table[i + 1],
// are read with one 8-byte load and sorted into two registers by shuffles: GCC's own AVX2 build
// read them one float at a time, two loads and two inserts a lane.
__attribute__((target("avx2"))) inline __m256 lookup8(const float* table, __m256 end, __m256 last, __m256 x) {
  const __m256 abs_mask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
  const __m256 ax = _mm256_mul_ps(_mm256_and_ps(x, abs_mask),
                                  _mm256_set1_ps(static_cast<float>(WindowedSinc::kSamplesPerUnit)));
  const __m256 a = _mm256_min_ps(ax, last);  // std::min(last, ax): NaN gives last
  const __m256i i = _mm256_cvttps_epi32(a);
  const __m256 f = _mm256_sub_ps(a, _mm256_cvtepi32_ps(i));
  alignas(32) int32_t at[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(at), i);
  auto pair = [&](int j) { return _mm_loadl_epi64(reinterpret_cast<const __m128i*>(table + at[j])); };
  // Lanes j, j + 1, j + 2, j + 3: (t0 t1) pairs to (t0 t0 t0 t0) and (t1 t1 t1 t1).
  auto quad = [&](int j, __m128& t0, __m128& t1) {
    const __m128 p01 = _mm_castsi128_ps(_mm_unpacklo_epi64(pair(j), pair(j + 1)));
    const __m128 p23 = _mm_castsi128_ps(_mm_unpacklo_epi64(pair(j + 2), pair(j + 3)));
    t0 = _mm_shuffle_ps(p01, p23, _MM_SHUFFLE(2, 0, 2, 0));
    t1 = _mm_shuffle_ps(p01, p23, _MM_SHUFFLE(3, 1, 3, 1));
  };
  __m128 lo0, lo1, hi0, hi1;
  quad(0, lo0, lo1);
  quad(4, hi0, hi1);
  const __m256 t0 = _mm256_set_m128(hi0, lo0), t1 = _mm256_set_m128(hi1, lo1);
  const __m256 v = _mm256_add_ps(t0, _mm256_mul_ps(f, _mm256_sub_ps(t1, t0)));
  const __m256 keep = _mm256_min_ps(
      _mm256_max_ps(_mm256_mul_ps(_mm256_sub_ps(end, ax), _mm256_set1_ps(1e30f)), _mm256_setzero_ps()),
      _mm256_set1_ps(1.0f));
  return _mm256_mul_ps(v, keep);
}

__attribute__((target("avx2"))) void jsinc_weights_avx2(const float* __restrict table, float table_end,
                                                        float table_last, float inv_s, float inv_t,
                                                        const float* __restrict ds,
                                                        const float* __restrict dt, float* __restrict w,
                                                        int n) {
  const __m256 end = _mm256_set1_ps(table_end), last = _mm256_set1_ps(table_last);
  const __m256 is = _mm256_set1_ps(inv_s), it = _mm256_set1_ps(inv_t);
  int m = 0;
  for (; m + 8 <= n; m += 8) {
    const __m256 a = _mm256_mul_ps(lookup8(table, end, last, _mm256_mul_ps(_mm256_loadu_ps(ds + m), is)), is);
    const __m256 b = _mm256_mul_ps(lookup8(table, end, last, _mm256_mul_ps(_mm256_loadu_ps(dt + m), it)), it);
    _mm256_storeu_ps(w + m, _mm256_mul_ps(a, b));
  }
  if (m < n) jsinc_weights_portable(table, table_end, table_last, inv_s, inv_t, ds + m, dt + m, w + m, n - m);
}

__attribute__((target("avx2"))) void sinc_row_avx2(const float* __restrict table, float table_end,
                                                   float table_last, float d0, float inv, float* __restrict w,
                                                   int n) {
  const __m256 end = _mm256_set1_ps(table_end), last = _mm256_set1_ps(table_last);
  const __m256 vinv = _mm256_set1_ps(inv), vd0 = _mm256_set1_ps(d0);
  const __m256i iota = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    const __m256 d = _mm256_add_ps(vd0, _mm256_cvtepi32_ps(_mm256_add_epi32(_mm256_set1_epi32(i), iota)));
    _mm256_storeu_ps(w + i, _mm256_mul_ps(lookup8(table, end, last, _mm256_mul_ps(d, vinv)), vinv));
  }
  if (i < n) {
    // the remainder, with the portable build's offsets d0 + i
    for (; i < n; ++i) w[i] = lookup(table, table_end, table_last, (d0 + static_cast<float>(i)) * inv) * inv;
  }
}

#endif

}  // namespace

#if defined(__x86_64__)
const CpuDispatch<JsincWeightsFn> jsinc_weights_builds(jsinc_weights_portable, Isa::avx2, jsinc_weights_avx2);
const CpuDispatch<SincRowFn> sinc_row_builds(sinc_row_portable, Isa::avx2, sinc_row_avx2);
#else
const CpuDispatch<JsincWeightsFn> jsinc_weights_builds(jsinc_weights_portable, Isa::portable,
                                                       jsinc_weights_portable);
const CpuDispatch<SincRowFn> sinc_row_builds(sinc_row_portable, Isa::portable, sinc_row_portable);
#endif

}  // namespace splat
