#pragma once
/// Footprints of one pixel in texture space, from the Jacobian J = du/dx (texels per pixel,
/// paper Eq. 2).

#include <algorithm>
#include <cmath>
#include <string>

#include "core/geometry/linalg.hpp"

namespace splat {

/// Which sums of |J| give the footprint's extents along the texture axes (docs/design.md section 3).
/// `rows` (default, the consistent reading of Eq. 3): sigma_s = |J11| + |J12|, the extent along s
/// of the pixel's image. `columns` (Eq. 3 as printed): sigma_s = |J11| + |J21|, the length of the
/// image of one screen-x step; it agrees with `rows` only for axis-aligned maps.
enum class FootprintRule { rows, columns };
FootprintRule parse_footprint_rule(const std::string& name, const std::string& where);

/// Eq. 3: the sinc's scale along each texture axis, at least 1 texel (the reconstruction filter).
struct AxisFootprint {
  double sigma_s = 1, sigma_t = 1;
};
AxisFootprint axis_footprint(const Mat2& jacobian, FootprintRule rule);

/// The singular values of J, s1 >= s2 >= 0: how far a pixel's image reaches along its axes.
struct FootprintScales {
  double s1 = 0, s2 = 0;
};
/// J = U S V^T: `e1`, `e2` the columns of U (texture-space directions), with its scales.
struct PrincipalFootprint : FootprintScales {
  Vec2 e1{1, 0}, e2{0, 1};
};
/// Closed form from the eigen decomposition of J J^T (2x2 symmetric), no iteration.
PrincipalFootprint principal_footprint(const Mat2& jacobian);
/// The scales of J = A^-1 from A (pixels per texel) without inverting it or finding the axes:
/// A's singular values are (sqrt(p) + sqrt(q)) / 2 and |det A| over that, with
/// p = (a11 + a22)^2 + (a21 - a12)^2 and q = (a11 - a22)^2 + (a21 + a12)^2, and J's are their
/// reciprocals (the level of detail needs only these, for every sample: inline).
inline FootprintScales inverse_scales(const Mat2& a) {
  const double p = (a(0, 0) + a(1, 1)) * (a(0, 0) + a(1, 1)) + (a(1, 0) - a(0, 1)) * (a(1, 0) - a(0, 1));
  const double q = (a(0, 0) - a(1, 1)) * (a(0, 0) - a(1, 1)) + (a(1, 0) + a(0, 1)) * (a(1, 0) + a(0, 1));
  const double major = 0.5 * (std::sqrt(p) + std::sqrt(q));  // A's larger singular value
  const double det = std::abs(a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0));
  // A's smaller one is det / major (not the difference of the roots, which cancels)
  FootprintScales f;
  f.s1 = major / det, f.s2 = 1 / major;
  return f;
}

/// J with its singular values clamped to `max_extent` texels per pixel (J = U S V^T ->
/// U min(S, max) V^T): the forward renderer's footprint budget, the counterpart of the backward
/// pyramid level. Returns J unchanged when it fits (inline: most footprints do, and the forward's
/// sampling asks for every sample).
Mat2 clamp_footprint_past(const Mat2& jacobian, double max_extent, bool* clamped);
inline Mat2 clamp_footprint(const Mat2& j, double max_extent, bool* clamped = nullptr) {
  // s1 from the invariants of J J^T first: most footprints fit, and need no angle.
  const double a = j.row(0).squaredNorm(), b = j.row(0).dot(j.row(1)), c = j.row(1).squaredNorm();
  const double s1_squared = 0.5 * (a + c) + std::sqrt(std::max(0.0, 0.25 * (a - c) * (a - c) + b * b));
  if (!(s1_squared > max_extent * max_extent)) {
    if (clamped) *clamped = false;
    return j;
  }
  return clamp_footprint_past(j, max_extent, clamped);
}

/// EWA resampling filter's covariance in texture space: a Gaussian of std 1/2 pixel mapped by J
/// plus one of std 1/2 texel, V = (J J^T + I) / 4 (Zwicker et al. 2001, Heckbert 1989).
inline Mat2 ewa_covariance(const Mat2& jacobian) {
  return (jacobian * jacobian.transpose() + Mat2::Identity()) / 4.0;
}

}  // namespace splat
