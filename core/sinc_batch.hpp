#pragma once
/// Batched lookups in a WindowedSinc's table: the splatter's per-pixel jsinc weights and the
/// gather's rows of weights. Built for AVX2 as well as for any x86-64 (GCC's target_clones
/// picks one at load time), so where AVX2 is there the lookups are gathered eight at a time.
/// The arithmetic is the scalar lookup's, operation for operation (no FMA), so the weights are
/// the same on every machine (a zero weight may come out as -0). The file is built with
/// -fno-trapping-math, without which GCC forms no float min or max and keeps the loop scalar;
/// it changes no result.

namespace splat {

/// w[m] = k(ds[m] inv_s) inv_s * k(dt[m] inv_t) inv_t for m < n, with k the table of a
/// WindowedSinc (its table(), table_end(), table_last()) read as WindowedSinc::operator().
void jsinc_weights(const float* table, float table_end, float table_last, float inv_s, float inv_t,
                   const float* ds, const float* dt, float* w, int n);

/// w[i] = k((d0 + i) inv) inv for i < n: one axis of a separable gather (DESIGN section 4),
/// the offsets of a row of texel centers one texel apart. Pass n rounded up to a multiple of
/// kSincRowLanes (the extra weights are those of texels past the box) and w that long.
void sinc_row(const float* table, float table_end, float table_last, float d0, float inv, float* w, int n);
constexpr int kSincRowLanes = 8;

}  // namespace splat
