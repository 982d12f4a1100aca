#pragma once
/// `jinc` (beyond the paper; docs/filters.md, "jinc"): the 2D ideal low-pass turned to the
/// footprint. A separable kernel's pass band is a square, so a grating at 30 degrees to the texel
/// axes reaches past the pixel's Nyquist disc along the square's diagonal and aliases; the
/// low-pass of a disc is radial. With J = U S V^T, e1, e2 the columns of U and a_i = max(S_i, 1)
/// as `jsinc-aniso`'s axes (kernel_jsinc_aniso.hpp),
///   rho_radial(du) = k(|(e1.du / a1, e2.du / a2)|) / (a1 a2),
///   k(r) = jinc(c r) w(r / R),  jinc(x) = 2 J1(pi x) / (pi x),
/// whose spectrum is a disc of radius c/2 cycles per texel at footprint 1, so c/2 cycles per
/// pixel once stretched by the footprint; c (the cutoff scale) trades the pass band's edge for
/// aliasing, the window w and the radius R (in texels at footprint 1) the ripple. k is
/// normalized as a radial profile: 2 pi int_0^R k(r) r dr = 1.
///
/// A radial kernel does not interpolate: jinc(c r) is not zero at the texel lattice's points,
/// so an identity warp would soften the texture. Where the footprint is at most a texel along
/// both axes no prefilter is needed, and the kernel hands over to the separable interpolating
/// kernel on the texel axes (Lanczos-3, `jsinc` at unit scale): with s1 >= s2 the singular
/// values, sigma = max(s1, 1) and h the hand-over's end,
///   rho = (1 - t) L(ds / sigma) L(dt / sigma) / sigma^2 + t rho_radial,
///   t = smoothstep((s1 - 1) / (h - 1)),
/// a blend of two kernels of integral 1, so of integral 1, and continuous in J: the response
/// has no seam where the hand-over begins or ends. L is scaled by s1 on both texel axes, the
/// prefilter of an isotropic footprint, so that between 1 and h it does not alias; at s1 <= 1
/// it is L(ds) L(dt), zero at every other texel: an identity warp, a turn or a magnification
/// interpolates.

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/filters/filter_entry.hpp"
#include "core/filters/kernel1d.hpp"
#include "core/filters/kernel_jsinc_aniso.hpp"
#include "core/geometry/footprint.hpp"

namespace splat {

/// k(r) = jinc(c r) w(r / R) on [0, R], sampled 1024 times a texel, for a KernelTable (radial).
/// `window` lanczos is the jinc's own (jinc(x r / R), x = 1.2197 the first zero of jinc: the
/// radial counterpart of Lanczos' sinc window); kaiser, hann and none as for the sinc.
std::vector<double> jinc_profile(double radius, double cutoff_scale, Window window, double kaiser_beta);

/// jinc(x) = 2 J1(pi x) / (pi x), 1 at 0: the radial profile whose 2D spectrum is the disc of
/// radius 1/2.
double jinc(double x);

struct JincKernel {
  std::shared_ptr<const KernelTable> radial;        ///< k, normalized as a radial profile
  std::shared_ptr<const WindowedSinc> interpolant;  ///< L, the separable interpolating kernel
  double hand_over = 1.5;                           ///< h: s1 where the radial kernel has taken over

  struct Footprint {
    ClampedAxes axes;
    float t;              ///< the radial kernel's share
    float inv_sigma;      ///< 1 / sigma, L's scale
    float radius;         ///< R, for the row spans
    float q11, q12, q22;  ///< the radial support |x| < R as the conic du^T Q du < R^2
  };
  static constexpr const char* name = "jinc";
  static constexpr bool separable = false;

  Footprint footprint(const Mat2& jacobian) const {
    Footprint f;
    f.axes = clamped_axes(jacobian);
    const double s1 = principal_footprint(jacobian).s1;
    const double x = std::clamp((s1 - 1) / (hand_over - 1), 0.0, 1.0);
    f.t = static_cast<float>(x * x * (3 - 2 * x));
    f.inv_sigma = static_cast<float>(1 / std::max(s1, 1.0));
    f.radius = static_cast<float>(radial->radius());
    // |x|^2 = (e1.du)^2 / a1^2 + (e2.du)^2 / a2^2 = du^T (e1 e1^T / a1^2 + e2 e2^T / a2^2) du
    const float i1 = f.axes.inv1 * f.axes.inv1, i2 = f.axes.inv2 * f.axes.inv2;
    f.q11 = f.axes.e1s * f.axes.e1s * i1 + f.axes.e2s * f.axes.e2s * i2;
    f.q12 = f.axes.e1s * f.axes.e1t * i1 + f.axes.e2s * f.axes.e2t * i2;
    f.q22 = f.axes.e1t * f.axes.e1t * i1 + f.axes.e2t * f.axes.e2t * i2;
    return f;
  }
  double extent(const Footprint& f) const { return std::max(f.axes.a1, f.axes.a2); }
  /// The bounding box of the radial kernel's ellipse, and of L's square while it has a share.
  Vec2 half_extent(const Footprint& f) const {
    const ClampedAxes& a = f.axes;
    Vec2 h(0, 0);
    if (f.t > 0) {
      const double r = f.radius;
      h = {r * std::hypot(a.a1 * a.e1s, a.a2 * a.e2s), r * std::hypot(a.a1 * a.e1t, a.a2 * a.e2t)};
    }
    if (f.t < 1) {
      const double l = interpolant->radius() / f.inv_sigma;
      h = h.cwiseMax(Vec2(l, l));
    }
    return h;
  }
  /// The ellipse's rectangle in its axes, grown to hold L's square while L has a share.
  TurnedSupport turned_support(const Footprint& f) const {
    TurnedSupport s = turned_axes_support(f.axes, f.t > 0 ? f.radius : 0.0);
    if (f.t < 1) {
      const double l = std::sqrt(2.0) * interpolant->radius() / f.inv_sigma;
      s.r1 = std::max(s.r1, l), s.r2 = std::max(s.r2, l);
    }
    return s;
  }
  float weight(const Footprint& f, float ds, float dt) const {
    float w = 0;
    if (f.t > 0) {
      const ClampedAxes& a = f.axes;
      const float x1 = (a.e1s * ds + a.e1t * dt) * a.inv1, x2 = (a.e2s * ds + a.e2t * dt) * a.inv2;
      w = f.t * (*radial)(std::sqrt(x1 * x1 + x2 * x2)) * a.norm;
    }
    if (f.t < 1) {
      const float is = f.inv_sigma;
      w += (1 - f.t) * (*interpolant)(ds * is) * (*interpolant)(dt * is) * is * is;
    }
    return w;
  }
  /// The offsets ds of row dt where rho may be non-zero, [lo, hi]: the chord of the radial
  /// kernel's ellipse (q11 ds^2 + 2 q12 ds dt + q22 dt^2 < R^2), widened to L's square while
  /// L has a share. False if the row misses the support. A gather visits these texels only:
  /// the ellipse fills pi/4 of its bounding box, less when it is turned and thin.
  bool row_span(const Footprint& f, float dt, float& lo, float& hi) const {
    bool any = false;
    lo = 0, hi = 0;
    if (f.t > 0) {
      const float r2 = f.radius * f.radius, b = f.q12 * dt;
      const float disc = b * b - f.q11 * (f.q22 * dt * dt - r2);
      if (disc > 0) {
        const float root = std::sqrt(disc);
        lo = (-b - root) / f.q11, hi = (-b + root) / f.q11;
        any = true;
      }
    }
    const float l = static_cast<float>(interpolant->radius()) / f.inv_sigma;
    if (f.t < 1 && std::abs(dt) < l) {
      lo = any ? std::min(lo, -l) : -l, hi = any ? std::max(hi, l) : l;
      any = true;
    }
    return any;
  }
};

/// The registry's `jinc`.
FilterEntry jinc_entry();

}  // namespace splat
