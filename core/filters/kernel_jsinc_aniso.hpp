#pragma once
/// `jsinc-aniso` (beyond the paper; docs/design.md section 3): the sinc of Eq. 3 turned to the
/// footprint's principal axes. With J = U S V^T and e1, e2 the columns of U,
///   rho = k(e1.du / max(S1, 1)) k(e2.du / max(S2, 1)) / (max(S1, 1) max(S2, 1)).
/// Equal to `jsinc` for axis-aligned J; where `jsinc` blurs the bounding box of a diagonal
/// footprint, this one prefilters only along the direction that is minified.

#include <algorithm>
#include <memory>

#include "core/filters/filter_entry.hpp"
#include "core/filters/kernel.hpp"
#include "core/filters/kernel1d.hpp"
#include "core/geometry/footprint.hpp"

namespace splat {

/// J's principal frame with its scales clamped to at least 1, as `jsinc-aniso` and the radial
/// table kernel (kernel_table.hpp) read it: offsets turned onto e1, e2 and divided by max(S_i, 1).
struct ClampedAxes {
  float e1s, e1t, e2s, e2t;  ///< principal texture-space directions
  float inv1, inv2;          ///< 1 / max(S_i, 1)
  float norm;                ///< 1 / (max(S1,1) max(S2,1)): integral 1
  double a1, a2;             ///< max(S_i, 1)
};

inline ClampedAxes clamped_axes(const Mat2& jacobian) {
  PrincipalFootprint p = principal_footprint(jacobian);
  double a1 = std::max(p.s1, 1.0), a2 = std::max(p.s2, 1.0);
  return {static_cast<float>(p.e1.x()),
          static_cast<float>(p.e1.y()),
          static_cast<float>(p.e2.x()),
          static_cast<float>(p.e2.y()),
          static_cast<float>(1 / a1),
          static_cast<float>(1 / a2),
          static_cast<float>(1 / (a1 * a2)),
          a1,
          a2};
}

/// The rectangle |e_i.du| <= r a_i: the support of a profile of radius r in these axes.
inline TurnedSupport turned_axes_support(const ClampedAxes& f, double r) {
  return {Vec2(f.e1s, f.e1t), Vec2(f.e2s, f.e2t), r * f.a1, r * f.a2};
}

struct JsincAnisoKernel {
  std::shared_ptr<const WindowedSinc> k;

  using Footprint = ClampedAxes;
  static constexpr const char* name = "jsinc-aniso";
  static constexpr bool separable = false;

  Footprint footprint(const Mat2& jacobian) const { return clamped_axes(jacobian); }
  double extent(const Footprint& f) const { return std::max(f.a1, f.a2); }
  /// Bounding box of the rotated rectangle |e1.du| < R a1, |e2.du| < R a2.
  Vec2 half_extent(const Footprint& f) const {
    const double r = k->radius();
    return {r * (f.a1 * std::abs(f.e1s) + f.a2 * std::abs(f.e2s)),
            r * (f.a1 * std::abs(f.e1t) + f.a2 * std::abs(f.e2t))};
  }
  TurnedSupport turned_support(const Footprint& f) const { return turned_axes_support(f, k->radius()); }
  float weight(const Footprint& f, float ds, float dt) const {
    return (*k)((f.e1s * ds + f.e1t * dt) * f.inv1) * (*k)((f.e2s * ds + f.e2t * dt) * f.inv2) * f.norm;
  }
};

/// The registry's `jsinc-aniso`.
FilterEntry jsinc_aniso_entry();

}  // namespace splat
