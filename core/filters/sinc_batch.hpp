#pragma once
/// Batched lookups in a WindowedSinc's table: the splatter's per-pixel jsinc weights and the
/// gather's rows of weights. Where the CPU has AVX2 (picked when the program loads), eight
/// lookups a step, each lane's two table samples read with one load; elsewhere the portable
/// build, which GCC vectorizes for SSE2. The arithmetic is the scalar lookup's, operation for
/// operation (no FMA), so the weights are the same on every machine (a zero weight may come
/// out as -0). The file is built with -fno-trapping-math, without which GCC forms no float min
/// or max and keeps the portable loop scalar; it changes no result.

#include "core/base/cpu_dispatch.hpp"

namespace splat {

/// The portable and AVX2 builds of the two functions below (core/base/cpu_dispatch.hpp).
using JsincWeightsFn = void (*)(const float*, float, float, float, float, const float*, const float*, float*,
                                int);
using SincRowFn = void (*)(const float*, float, float, float, float, float*, int);
extern const CpuDispatch<JsincWeightsFn> jsinc_weights_builds;
extern const CpuDispatch<SincRowFn> sinc_row_builds;

/// w[m] = k(ds[m] inv_s) inv_s * k(dt[m] inv_t) inv_t for m < n, with k the table of a
/// WindowedSinc (its table(), table_end(), table_last()) read as WindowedSinc::operator().
inline void jsinc_weights(const float* table, float table_end, float table_last, float inv_s, float inv_t,
                          const float* ds, const float* dt, float* w, int n) {
  jsinc_weights_builds.active()(table, table_end, table_last, inv_s, inv_t, ds, dt, w, n);
}

/// w[i] = k((d0 + i) inv) inv for i < n: one axis of a separable gather (docs/design.md section 4),
/// the offsets of a row of texel centers one texel apart. Pass n rounded up to a multiple of
/// kSincRowLanes (the extra weights are those of texels past the box) and w that long.
inline void sinc_row(const float* table, float table_end, float table_last, float d0, float inv, float* w,
                     int n) {
  sinc_row_builds.active()(table, table_end, table_last, d0, inv, w, n);
}
constexpr int kSincRowLanes = 8;

}  // namespace splat
