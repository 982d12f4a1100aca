#pragma once
/// `jsinc`, the paper's filter (Eq. 3, consistent reading; docs/design.md section 3):
///   rho(ds, dt; J) = k(ds / sigma_s) k(dt / sigma_t) / (sigma_s sigma_t),
/// with k a windowed sinc of `radius` lobes and sigma = max(footprint extent, 1) along each
/// texture axis. The reconstruction sinc (passband 1/2 cycle per texel) convolved with the pixel
/// prefilter mapped into texture space (passband 1/(2 sigma)) is the sinc of the narrower band,
/// hence sinc(d / max(sigma, 1)). Separable along s and t.

#include <cmath>
#include <memory>

#include "core/filters/filter_entry.hpp"
#include "core/filters/kernel1d.hpp"
#include "core/filters/sinc_batch.hpp"
#include "core/geometry/footprint.hpp"

namespace splat {

struct JsincKernel {
  std::shared_ptr<const WindowedSinc> k;
  FootprintRule rule = FootprintRule::rows;

  struct Footprint {
    float inv_s, inv_t;  ///< 1 / sigma
    double sigma_s, sigma_t;
  };
  static constexpr const char* name = "jsinc";
  static constexpr bool separable = true;
  /// The splatter may cut the axis-aligned support across the footprint (kernel.hpp).
  static constexpr bool clip_to_footprint = true;

  Footprint footprint(const Mat2& jacobian) const {
    AxisFootprint a = axis_footprint(jacobian, rule);
    return {static_cast<float>(1 / a.sigma_s), static_cast<float>(1 / a.sigma_t), a.sigma_s, a.sigma_t};
  }
  double extent(const Footprint& f) const { return std::max(f.sigma_s, f.sigma_t); }
  Vec2 half_extent(const Footprint& f) const { return {k->radius() * f.sigma_s, k->radius() * f.sigma_t}; }
  float weight_s(const Footprint& f, float ds) const { return (*k)(ds * f.inv_s) * f.inv_s; }
  float weight_t(const Footprint& f, float dt) const { return (*k)(dt * f.inv_t) * f.inv_t; }
  float weight(const Footprint& f, float ds, float dt) const { return weight_s(f, ds) * weight_t(f, dt); }
  /// weight_s (weight_t) at the n offsets d0, d0 + 1, ... into w, and their sum in order: a
  /// gather's row of weights, batched (sinc_row). w holds n rounded up to kSincRowLanes.
  float row_weights_s(const Footprint& f, float d0, float* w, int n) const { return row(f.inv_s, d0, w, n); }
  float row_weights_t(const Footprint& f, float d0, float* w, int n) const { return row(f.inv_t, d0, w, n); }
  /// weight at the n offsets (ds[m], dt[m]) into w, n a multiple of 8 (jsinc_weights).
  void batch_weights(const Footprint& f, const float* ds, const float* dt, float* w, int n) const {
    jsinc_weights(k->table(), k->table_end(), k->table_last(), f.inv_s, f.inv_t, ds, dt, w, n);
  }

 private:
  float row(const float inv, const float d0, float* w, int n) const {
    // A footprint of at most a texel (sigma clamped to 1): the polyphase row, no lookups.
    if (inv == 1.0f && n <= k->unit_row_lanes()) {
      const float sum = k->unit_row(d0, w, n);
      if (!std::isnan(sum)) return sum;  // NaN: d0 off the table's phases
    }
    sinc_row(k->table(), k->table_end(), k->table_last(), d0, inv, w,
             (n + kSincRowLanes - 1) / kSincRowLanes * kSincRowLanes);
    float sum = 0;
    for (int i = 0; i < n; ++i) sum += w[i];
    return sum;
  }
};

/// The registry's `jsinc`.
FilterEntry jsinc_entry();

}  // namespace splat
