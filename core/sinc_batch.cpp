#include "sinc_batch.hpp"

#include <algorithm>
#include <cmath>

#include "kernel1d.hpp"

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

}  // namespace

__attribute__((target_clones("avx2", "default"))) void jsinc_weights(
    const float* __restrict table, float table_end, float table_last, float inv_s, float inv_t,
    const float* __restrict ds, const float* __restrict dt, float* __restrict w, int n) {
  for (int m = 0; m < n; ++m)
    w[m] = lookup(table, table_end, table_last, ds[m] * inv_s) * inv_s *
           (lookup(table, table_end, table_last, dt[m] * inv_t) * inv_t);
}

__attribute__((target_clones("avx2", "default"))) void sinc_row(const float* __restrict table,
                                                                float table_end, float table_last, float d0,
                                                                float inv, float* __restrict w, int n) {
  for (int i = 0; i < n; ++i)
    w[i] = lookup(table, table_end, table_last, (d0 + static_cast<float>(i)) * inv) * inv;
}

}  // namespace splat
