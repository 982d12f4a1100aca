#pragma once
/// `gaussian`: a separable Gaussian scaled by the Jacobian as Eq. 3 scales the sinc,
///   rho(ds, dt; J) = g(ds / sigma_s) g(dt / sigma_t) / (sigma_s sigma_t),
/// with sigma = max(footprint extent, 1) along each texture axis (`rows` of |J|), and g a
/// Gaussian of standard deviation `sigma` texels, cut at `cutoff` standard deviations and scaled
/// so that it still integrates to 1: g(x) = exp(-x^2 / (2 sigma^2)) / (sigma sqrt(2 pi) erf(c/sqrt 2)).
/// The example kernel of docs/adding-a-kernel.md: smooth, never negative, so it neither rings nor
/// aliases much, and it blurs (it does not interpolate: an identity warp softens the texture).

#include <cmath>

#include "core/filters/filter_entry.hpp"
#include "core/geometry/footprint.hpp"

namespace splat {

struct GaussianKernel {
  static constexpr const char* name = "gaussian";
  static constexpr bool separable = true;

  double sigma = 0.5;   ///< standard deviation in texels at footprint 1
  double cutoff = 3.0;  ///< the cut, in standard deviations

  struct Footprint {
    float inv_s, inv_t;  ///< 1 / sigma_s, 1 / sigma_t (the footprint's scales)
    float a, norm;       ///< g(x) = norm exp(-a x^2) for |x| < reach
    float reach;         ///< cutoff * sigma
    double sigma_s, sigma_t;
  };

  Footprint footprint(const Mat2& jacobian) const {
    const AxisFootprint f = axis_footprint(jacobian, FootprintRule::rows);
    const double norm = 1 / (sigma * std::sqrt(2 * M_PI) * std::erf(cutoff / std::sqrt(2.0)));
    return {static_cast<float>(1 / f.sigma_s),
            static_cast<float>(1 / f.sigma_t),
            static_cast<float>(1 / (2 * sigma * sigma)),
            static_cast<float>(norm),
            static_cast<float>(cutoff * sigma),
            f.sigma_s,
            f.sigma_t};
  }
  double extent(const Footprint& f) const { return std::max(f.sigma_s, f.sigma_t); }
  Vec2 half_extent(const Footprint& f) const { return {f.reach * f.sigma_s, f.reach * f.sigma_t}; }
  float weight_s(const Footprint& f, float ds) const { return g(f, ds * f.inv_s) * f.inv_s; }
  float weight_t(const Footprint& f, float dt) const { return g(f, dt * f.inv_t) * f.inv_t; }
  float weight(const Footprint& f, float ds, float dt) const { return weight_s(f, ds) * weight_t(f, dt); }

 private:
  static float g(const Footprint& f, float x) {
    return std::abs(x) < f.reach ? f.norm * std::exp(-f.a * x * x) : 0.0f;
  }
};

/// The registry's `gaussian`.
FilterEntry gaussian_entry();

}  // namespace splat
