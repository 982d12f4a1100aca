#include "splat/forward/splat_sums.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#if defined(__x86_64__)
#include <immintrin.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace splat {

namespace {

// The depth test of docs/design.md section 5: false where the splat's depth d is off the visible
// surface v, or where nothing is seen and splats are clipped to coverage.
inline bool passes(const SplatAdd& s, float d, float v) {
  if (!(d > 0) || !s.depth_test) return true;
  if (s.back) v = -v;
  return !(std::isfinite(v) ? std::abs(d - v) > s.tol * v : s.coverage);
}

// One pixel of the definition: weight w (times the scale already), depth d.
inline void add_tested(const Sums& sums, int x, int y, float w, float d, const SplatAdd& s) {
  if (w != 0.0f && passes(s, d, s.depth_test ? sums.visible[sums.index(x, y)] : 0.0f))
    add_pixel(sums, x, y, w, d, s);
}

// Row r of a splat's rows: its span [xa, xb) of row y, its weights and depths (from element k
// on; k moves past them), and the sums' arrays of that row, from its first pixel held (column
// Sums::x0: a pixel x of the image is element x - x0 of them).
struct SumRow {
  int xa, xb, y;
  const float *weight, *depth;
  float *w, *wd, *colors, *normals;  ///< wd and normals null when not kept
  uint8_t* landed;
  uint32_t* count;  ///< null when not kept
  const float* visible;
};
inline SumRow sum_row(const Sums& sums, const SplatRows& rows, int r, int& k) {
  const int y = rows.y0 + r, xa = rows.xa[r], xb = rows.xb[r];
  const size_t i = sums.index(sums.x0, y);
  const SumRow q{xa,
                 xb,
                 y,
                 rows.weight + k,
                 rows.depth + k,
                 sums.w + i,
                 sums.wd ? sums.wd + i : nullptr,
                 sums.wc + 4 * i,
                 sums.wn ? sums.wn + 3 * i : nullptr,
                 sums.landed + i,
                 sums.count ? sums.count + i : nullptr,
                 sums.visible + i};
  k += std::max(xb - xa, 0);
  return q;
}

// kLanded<N>[m]: N bytes, byte l 1 where bit l of the lane mask m is set; or'd into `landed`.
template <int N, class T>
constexpr auto landed_bytes() {
  struct Table {
    T v[1 << N];
  } t{};
  for (int m = 0; m < (1 << N); ++m)
    for (int l = 0; l < N; ++l)
      if (m >> l & 1) t.v[m] |= T(1) << (8 * l);
  return t;
}
constexpr auto kLanded4 = landed_bytes<4, uint32_t>();
constexpr auto kLanded8 = landed_bytes<8, uint64_t>();

template <class T>
inline void mark_landed(uint8_t* p, T bytes) {
  T v;
  std::memcpy(&v, p, sizeof v);
  v |= bytes;
  std::memcpy(p, &v, sizeof v);
}

}  // namespace

void add_rows_scalar(const Sums& sums, const SplatRows& rows, float scale, const SplatAdd& s) {
  int k = 0;
  for (int r = 0; r < rows.rows; ++r)
    for (int x = rows.xa[r]; x < rows.xb[r]; ++x, ++k)
      add_tested(sums, x, rows.y0 + r, rows.weight[k] * scale, rows.depth[k], s);
}

void unblock_row(float* row, int width, int channels, float* scratch) {
  std::copy_n(row, static_cast<size_t>(channels) * width, scratch);
  for (int x = 0; x < width; ++x)
    for (int c = 0; c < channels; ++c) row[x * channels + c] = scratch[blocked_offset(x, c, channels, width)];
}

// Both vector builds step through a row's whole blocks, lane l of a step at pixel x + l and
// span element x + l - xa. The lanes off the span (before xa, or at xb and past, read up to a
// step past the rows' end) are kept out by the mask, as are zero weights and failed depth
// tests: their adds are selected zeros. Pixels past the row's last whole block are the
// definition's, one at a time.

#if defined(__SSE2__)

namespace {
inline void add4(float* p, __m128 term) {
  _mm_storeu_ps(p, _mm_add_ps(_mm_loadu_ps(p), term));
}
}  // namespace

void add_rows_portable(const Sums& sums, const SplatRows& rows, float scale, const SplatAdd& s) {
  const __m128 zero = _mm_setzero_ps(), vscale = _mm_set1_ps(scale), tol = _mm_set1_ps(s.tol);
  const __m128 inf = _mm_set1_ps(INFINITY);
  const __m128 abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
  const __m128 coverage = _mm_castsi128_ps(_mm_set1_epi32(s.coverage ? -1 : 0));
  const __m128 side = _mm_set1_ps(s.back ? -0.0f : 0.0f);  // the sign bit flipped for a back's splat
  const __m128 r = _mm_set1_ps(s.r), g = _mm_set1_ps(s.g), b = _mm_set1_ps(s.b), a = _mm_set1_ps(s.a);
  const __m128 nx = _mm_set1_ps(s.nx), ny = _mm_set1_ps(s.ny), nz = _mm_set1_ps(s.nz);
  const __m128i iota = _mm_setr_epi32(0, 1, 2, 3);
  const int ox = sums.x0, whole = ox + sums.width / kSumBlock * kSumBlock;  // image columns
  for (int row = 0, k = 0; row < rows.rows; ++row) {
    const SumRow q = sum_row(sums, rows, row, k);
    const int xa = q.xa, xb = q.xb, y = q.y;
    const float *weight = q.weight, *depth = q.depth;
    int x = xa;
    // SSE2 cannot move lanes by a variable count: up to a multiple of 4 one at a time (ox is one).
    for (; x < xb && x % 4 != 0; ++x) add_tested(sums, x, y, weight[x - xa] * scale, depth[x - xa], s);
    for (; x < std::min(xb, whole); x += 4) {
      const int e = x - xa;
      const __m128 on_span = _mm_castsi128_ps(_mm_cmplt_epi32(iota, _mm_set1_epi32(xb - x)));
      const __m128 w0 = _mm_mul_ps(_mm_loadu_ps(weight + e), vscale), d = _mm_loadu_ps(depth + e);
      __m128 keep = _mm_and_ps(on_span, _mm_cmpneq_ps(w0, zero));  // NaN is kept, as w == 0 keeps it
      if (s.depth_test) {
        const __m128 v = _mm_xor_ps(_mm_loadu_ps(q.visible + (x - ox)), side);
        const __m128 finite = _mm_cmplt_ps(_mm_and_ps(v, abs_mask), inf);
        const __m128 off = _mm_cmpgt_ps(_mm_and_ps(_mm_sub_ps(d, v), abs_mask), _mm_mul_ps(tol, v));
        const __m128 fails = _mm_or_ps(_mm_and_ps(finite, off), _mm_andnot_ps(finite, coverage));
        keep = _mm_andnot_ps(_mm_and_ps(_mm_cmpgt_ps(d, zero), fails), keep);
      }
      const int kept = _mm_movemask_ps(keep);
      if (kept == 0) continue;
      const __m128 w = _mm_and_ps(w0, keep);
      add4(q.w + (x - ox), w);
      mark_landed(q.landed + (x - ox), kLanded4.v[kept]);
      if (q.wd) add4(q.wd + (x - ox), _mm_and_ps(_mm_mul_ps(w, d), keep));
      // The product before the mask: a kept pixel of weight w and color inf adds inf, a missed one 0.
      float* c = q.colors + blocked_offset(x - ox, 0, 4, sums.width);
      add4(c, _mm_and_ps(_mm_mul_ps(w, r), keep));
      add4(c + kSumBlock, _mm_and_ps(_mm_mul_ps(w, g), keep));
      add4(c + 2 * kSumBlock, _mm_and_ps(_mm_mul_ps(w, b), keep));
      add4(c + 3 * kSumBlock, _mm_and_ps(_mm_mul_ps(w, a), keep));
      if (q.normals) {
        float* n = q.normals + blocked_offset(x - ox, 0, 3, sums.width);
        add4(n, _mm_and_ps(_mm_mul_ps(w, nx), keep));
        add4(n + kSumBlock, _mm_and_ps(_mm_mul_ps(w, ny), keep));
        add4(n + 2 * kSumBlock, _mm_and_ps(_mm_mul_ps(w, nz), keep));
      }
      if (q.count) {
        __m128i* count = reinterpret_cast<__m128i*>(q.count + (x - ox));
        _mm_storeu_si128(count, _mm_sub_epi32(_mm_loadu_si128(count), _mm_castps_si128(keep)));
      }
    }
    for (; x < xb; ++x) add_tested(sums, x, y, weight[x - xa] * scale, depth[x - xa], s);
  }
}

#else

void add_rows_portable(const Sums& sums, const SplatRows& rows, float scale, const SplatAdd& s) {
  add_rows_scalar(sums, rows, scale, s);
}

#endif

namespace {

#if defined(__x86_64__)
// (a function, not a lambda: a lambda would not get the enclosing function's target)
__attribute__((target("avx2"))) inline void add8(float* p, __m256 term) {
  _mm256_storeu_ps(p, _mm256_add_ps(_mm256_loadu_ps(p), term));
}

__attribute__((target("avx2"))) void add_rows_avx2(const Sums& sums, const SplatRows& rows, float scale,
                                                   const SplatAdd& s) {
  const __m256 zero = _mm256_setzero_ps(), vscale = _mm256_set1_ps(scale), tol = _mm256_set1_ps(s.tol);
  const __m256 inf = _mm256_set1_ps(INFINITY);
  const __m256 abs_mask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
  const __m256 coverage = _mm256_castsi256_ps(_mm256_set1_epi32(s.coverage ? -1 : 0));
  const __m256 side = _mm256_set1_ps(s.back ? -0.0f : 0.0f);
  const __m256 r = _mm256_set1_ps(s.r), g = _mm256_set1_ps(s.g), b = _mm256_set1_ps(s.b),
               a = _mm256_set1_ps(s.a);
  const __m256 nx = _mm256_set1_ps(s.nx), ny = _mm256_set1_ps(s.ny), nz = _mm256_set1_ps(s.nz);
  const __m256i iota = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7), none = _mm256_set1_epi32(-1);
  const int ox = sums.x0, whole = ox + sums.width / kSumBlock * kSumBlock;  // image columns
  for (int row = 0, k = 0; row < rows.rows; ++row) {
    const SumRow q = sum_row(sums, rows, row, k);
    const int xa = q.xa, xb = q.xb, y = q.y;
    const float *weight = q.weight, *depth = q.depth;
    for (int x = xa / kSumBlock * kSumBlock; x < std::min(xb, whole); x += kSumBlock) {
      const int e0 = x - xa;  // lane 0's span element, -7 to xb - xa - 1
      const __m256i e = _mm256_add_epi32(iota, _mm256_set1_epi32(e0));
      __m256 w0, d;
      if (e0 >= 0) {
        w0 = _mm256_loadu_ps(weight + e0), d = _mm256_loadu_ps(depth + e0);
      } else {  // the row's first block: its elements from 0, moved up to their lanes
        w0 = _mm256_permutevar8x32_ps(_mm256_loadu_ps(weight), e);
        d = _mm256_permutevar8x32_ps(_mm256_loadu_ps(depth), e);
      }
      w0 = _mm256_mul_ps(w0, vscale);
      const __m256 on_span = _mm256_castsi256_ps(
          _mm256_and_si256(_mm256_cmpgt_epi32(e, none), _mm256_cmpgt_epi32(_mm256_set1_epi32(xb - xa), e)));
      __m256 keep = _mm256_and_ps(on_span, _mm256_cmp_ps(w0, zero, _CMP_NEQ_UQ));  // NaN is kept
      if (s.depth_test) {
        const __m256 v = _mm256_xor_ps(_mm256_loadu_ps(q.visible + (x - ox)), side);
        const __m256 finite = _mm256_cmp_ps(_mm256_and_ps(v, abs_mask), inf, _CMP_LT_OQ);
        const __m256 off =
            _mm256_cmp_ps(_mm256_and_ps(_mm256_sub_ps(d, v), abs_mask), _mm256_mul_ps(tol, v), _CMP_GT_OQ);
        const __m256 fails = _mm256_or_ps(_mm256_and_ps(finite, off), _mm256_andnot_ps(finite, coverage));
        keep = _mm256_andnot_ps(_mm256_and_ps(_mm256_cmp_ps(d, zero, _CMP_GT_OQ), fails), keep);
      }
      const int kept = _mm256_movemask_ps(keep);
      if (kept == 0) continue;
      const __m256 w = _mm256_and_ps(w0, keep);
      add8(q.w + (x - ox), w);
      mark_landed(q.landed + (x - ox), kLanded8.v[kept]);
      if (q.wd) add8(q.wd + (x - ox), _mm256_and_ps(_mm256_mul_ps(w, d), keep));
      float* c = q.colors + 4 * (x - ox);  // the block's channels, 8 floats each
      add8(c, _mm256_and_ps(_mm256_mul_ps(w, r), keep));
      add8(c + kSumBlock, _mm256_and_ps(_mm256_mul_ps(w, g), keep));
      add8(c + 2 * kSumBlock, _mm256_and_ps(_mm256_mul_ps(w, b), keep));
      add8(c + 3 * kSumBlock, _mm256_and_ps(_mm256_mul_ps(w, a), keep));
      if (q.normals) {
        float* n = q.normals + 3 * (x - ox);
        add8(n, _mm256_and_ps(_mm256_mul_ps(w, nx), keep));
        add8(n + kSumBlock, _mm256_and_ps(_mm256_mul_ps(w, ny), keep));
        add8(n + 2 * kSumBlock, _mm256_and_ps(_mm256_mul_ps(w, nz), keep));
      }
      if (q.count) {
        __m256i* count = reinterpret_cast<__m256i*>(q.count + (x - ox));
        _mm256_storeu_si256(count, _mm256_sub_epi32(_mm256_loadu_si256(count), _mm256_castps_si256(keep)));
      }
    }
    for (int x = std::max(xa, whole); x < xb; ++x)
      add_tested(sums, x, y, weight[x - xa] * scale, depth[x - xa], s);
  }
}
#endif

}  // namespace

#if defined(__x86_64__)
const CpuDispatch<AddRowsFn> add_rows_builds(add_rows_portable, Isa::avx2, add_rows_avx2);
#else
const CpuDispatch<AddRowsFn> add_rows_builds(add_rows_portable, Isa::portable, add_rows_portable);
#endif

}  // namespace splat
