#pragma once
/// The backward gather (docs/design.md section 4): color = sum_k c_k rho(u_k - u) / sum_k rho(u_k - u)
/// over the texels k whose centers u_k = (i + 1/2, j + 1/2) lie inside the kernel's support box.
/// A template over the kernel, so the per-texel work inlines (STYLE.md 5). Separable kernels
/// weigh each row and column once: (n_s + n_t) kernel evaluations instead of n_s n_t.
/// Texels outside the level under `border` addressing are black and still carry weight, so an
/// image fades to black at its edge exactly as if it were padded with zeros.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/base/rounding.hpp"
#include "core/filters/sinc_batch.hpp"
#include "core/image/block_sum.hpp"
#include "core/image/simd.hpp"
#include "core/texture/texture.hpp"

namespace splat {

struct GatherScratch {
  std::vector<float> ws, wt;
  std::vector<V4> ws4;  ///< ws broadcast to four lanes, for a block sum's wide rows
  std::vector<int> column;
};

/// Guards the division by the weight sum (sinc weights can cancel).
constexpr float kMinWeightSum = 1e-6f;

template <class K>
Rgba gather(const K& kernel, const typename K::Footprint& fp, const TextureLevel& level,
            const Addressing& address, double us, double ut, GatherScratch& scratch, uint64_t& texels) {
  Vec2 h = kernel.half_extent(fp);
  // A footprint wider than the whole level (only at the coarsest level, or a degenerate map)
  // is cut to twice the level, where every addressing mode has long since repeated itself.
  h.x() = std::min(h.x(), 2.0 * level.width + 8.0);
  h.y() = std::min(h.y(), 2.0 * level.height + 8.0);
  const int i0 = ceil_int(us - 0.5 - h.x()), i1 = floor_int(us - 0.5 + h.x());
  const int j0 = ceil_int(ut - 0.5 - h.y()), j1 = floor_int(ut - 0.5 + h.y());
  if (i1 < i0 || j1 < j0) return {};
  const int ni = i1 - i0 + 1, nj = j1 - j0 + 1;
  const bool inside = i0 >= 0 && i1 < level.width && j0 >= 0 && j1 < level.height;
  // Under `border` the texels outside the level are black: they add weight, not color, so the
  // color loops run over the part of the box inside the level only (a contiguous block). With
  // `border` on one axis alone, the box is resolved per texel, and a row or column that resolves
  // to none (-1) adds weight only.
  const bool clipped = inside || address.both(Address::border);
  const int ci0 = std::max(i0, 0), ci1 = std::min(i1, level.width - 1);
  const int cj0 = std::max(j0, 0), cj1 = std::min(j1, level.height - 1);
  if (clipped && (ci1 < ci0 || cj1 < cj0)) return {};  // the support lies wholly outside
  if (!clipped) {
    scratch.column.resize(ni);
    for (int i = 0; i < ni; ++i) scratch.column[i] = resolve_index(i0 + i, level.width, address.s);
  }

  V4 acc = V4::zero();
  float weight_sum = 0;
  if constexpr (K::separable) {
    // Grown, never shrunk: no per-lookup fill. Rows of weights may be computed in whole
    // batches of kSincRowLanes (sinc_row).
    const size_t ni_batched = (ni + kSincRowLanes - 1) / kSincRowLanes * kSincRowLanes,
                 nj_batched = (nj + kSincRowLanes - 1) / kSincRowLanes * kSincRowLanes;
    if (scratch.ws.size() < ni_batched) scratch.ws.resize(ni_batched), scratch.ws4.resize(ni_batched);
    if (scratch.wt.size() < nj_batched) scratch.wt.resize(nj_batched);
    float* ws = scratch.ws.data();
    float* wt = scratch.wt.data();
    float sum_s = 0, sum_t = 0;
    // The offset u_k - u of the box's first texel, then one texel more at a time, in float.
    const float ds0 = static_cast<float>(i0 + 0.5 - us), dt0 = static_cast<float>(j0 + 0.5 - ut);
    if constexpr (requires { kernel.row_weights_s(fp, ds0, ws, ni); }) {
      sum_s = kernel.row_weights_s(fp, ds0, ws, ni);
      sum_t = kernel.row_weights_t(fp, dt0, wt, nj);
    } else {
      for (int i = 0; i < ni; ++i) sum_s += ws[i] = kernel.weight_s(fp, ds0 + static_cast<float>(i));
      for (int j = 0; j < nj; ++j) sum_t += wt[j] = kernel.weight_t(fp, dt0 + static_cast<float>(j));
    }
    weight_sum = sum_s * sum_t;
    if (clipped) {
      texels += static_cast<uint64_t>(ci1 - ci0 + 1) * (cj1 - cj0 + 1);
      const int n = ci1 - ci0 + 1;
      acc = weighted_block_sum(ws + (ci0 - i0), scratch.ws4.data(), wt + (cj0 - j0), &level.at(ci0, cj0),
                               level.width, n, cj1 - cj0 + 1);
    } else {
      texels += static_cast<uint64_t>(ni) * nj;
      const int* column = scratch.column.data();
      for (int j = 0; j < nj; ++j) {
        const int rj = resolve_index(j0 + j, level.height, address.t);
        if (wt[j] == 0.0f || rj < 0) continue;
        const Rgba* row = &level.at(0, rj);
        V4 racc = V4::zero();
        if (address.s == Address::border) {
          for (int i = 0; i < ni; ++i)
            if (column[i] >= 0) racc = racc + V4::splat(ws[i]) * V4::load(row[column[i]]);
        } else {
          for (int i = 0; i < ni; ++i) racc = racc + V4::splat(ws[i]) * V4::load(row[column[i]]);
        }
        acc = acc + V4::splat(wt[j]) * racc;
      }
    }
  } else {
    for (int j = 0; j < nj; ++j) {
      const float dt = static_cast<float>(j0 + j + 0.5 - ut);
      // The row's texels: the whole box, or the kernel's own span of the row (row_span).
      int ia = 0, ib = ni - 1;
      if constexpr (requires(float lo, float hi) { kernel.row_span(fp, dt, lo, hi); }) {
        float lo, hi;
        if (!kernel.row_span(fp, dt, lo, hi)) continue;
        ia = std::max(ia, ceil_int(us - 0.5 + lo) - i0), ib = std::min(ib, floor_int(us - 0.5 + hi) - i0);
        if (ib < ia) continue;
      }
      texels += static_cast<uint64_t>(ib - ia + 1);
      const int row_index = clipped ? (j0 + j >= cj0 && j0 + j <= cj1 ? j0 + j : -1)
                                    : resolve_index(j0 + j, level.height, address.t);
      const Rgba* row = row_index < 0 ? nullptr : &level.at(0, row_index);
      for (int i = ia; i <= ib; ++i) {
        const float w = kernel.weight(fp, static_cast<float>(i0 + i + 0.5 - us), dt);
        if (w == 0.0f) continue;
        weight_sum += w;
        const int col = clipped ? (i0 + i >= ci0 && i0 + i <= ci1 ? i0 + i : -1) : scratch.column[i];
        if (!row || col < 0) continue;
        acc = acc + V4::splat(w) * V4::load(row[col]);
      }
    }
  }
  if (!(std::abs(weight_sum) >= kMinWeightSum)) return {};
  return (acc * V4::splat(1.0f / weight_sum)).store();
}

}  // namespace splat
