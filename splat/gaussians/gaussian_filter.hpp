#pragma once
/// The screen-space filters of Gaussian splats (docs/gaussians.md), chosen by
/// `render.gaussian_filter`, a SPEC of this registry:
///   dilate:variance=0.3       3DGS's rasterizer: S' + v I, the opacity left alone (the default)
///   compensated:variance=0.3  gsplat's `antialiased`: S' + v I, the opacity times
///                             sqrt(det S' / det(S' + v I)), so a splat keeps its mass
///   mip:variance=0.1          Mip-Splatting's 2D filter (its compensation included), and its 3D
///                             filter where a file has one (filter_3D)
///   ewa                       Zwicker et al.'s EWA: a unit-variance low-pass, compensated
///   analytic                  Analytic-Splatting: each Gaussian integrated over the pixel's square
///                             in the frame of its principal axes (exact erf, not the paper's
///                             logistic approximation)
///   jacobian:variance=1/12    the paper's: a per-pixel, Jacobian-scaled footprint (below)
///   none                      the Gaussians as they are (the reference's)
/// `jacobian`: the paper scales the prefilter by the Jacobian at each pixel, so its footprint is
/// the pixel's preimage. A volumetric splat has no texture plane; its own frame stands for one.
/// Each pixel's ray is followed exactly (no affine approximation at the mean): the Gaussian's
/// response is its ray integral, the 2D Gaussian of its marginal C in the plane across the ray,
/// at the ray's miss vector. The pixel's preimage in that plane is v A^-1 A^-T, with A the
/// projection's Jacobian at the ray's closest point to the mean restricted to the plane, and it
/// is convolved in: C + v A^-1 A^-T, the opacity times sqrt(det C / det(C + v A^-1 A^-T)) (the
/// filter preserves the splat's mass, as the paper's normalized kernel does). v = 1/12 is a box
/// pixel's variance, the pixel of the reference.

#include <string>

#include "core/base/registry.hpp"

namespace splat {

enum class GaussianFilterKind { dilate, analytic, jacobian, none };

struct GaussianFilter {
  GaussianFilterKind kind = GaussianFilterKind::dilate;
  double variance = 0.3;    ///< px^2: the dilation, or the pixel's preimage's variance (jacobian)
  bool compensate = false;  ///< scale the opacity by the square root of the determinants' ratio
  std::string spec;         ///< as it describes itself: "dilate:variance=0.3"
  /// Mip-Splatting's 3D filter where a file has one (`filter_3D`, GaussianCloud::filter_3d): each
  /// Gaussian's variances grown by its filter's square, its opacity times sqrt(det S / det S+)
  bool filter_3d = false;
};

const Registry<GaussianFilter>& gaussian_filter_registry();

/// Parses and checks a SPEC ("mip", "dilate:variance=0.2"); a UsageError names `where`.
GaussianFilter parse_gaussian_filter(const std::string& spec, const std::string& where);

}  // namespace splat
