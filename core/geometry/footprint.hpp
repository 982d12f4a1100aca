#pragma once
/// Footprints of one pixel in texture space, from the Jacobian J = du/dx (texels per pixel,
/// paper Eq. 2).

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
/// reciprocals (the level of detail needs only these, for every sample).
FootprintScales inverse_scales(const Mat2& a);

/// J with its singular values clamped to `max_extent` texels per pixel (J = U S V^T ->
/// U min(S, max) V^T): the forward renderer's footprint budget, the counterpart of the backward
/// pyramid level. Returns J unchanged when it fits.
Mat2 clamp_footprint(const Mat2& jacobian, double max_extent, bool* clamped = nullptr);

/// EWA resampling filter's covariance in texture space: a Gaussian of std 1/2 pixel mapped by J
/// plus one of std 1/2 texel, V = (J J^T + I) / 4 (Zwicker et al. 2001, Heckbert 1989).
inline Mat2 ewa_covariance(const Mat2& jacobian) {
  return (jacobian * jacobian.transpose() + Mat2::Identity()) / 4.0;
}

}  // namespace splat
