#pragma once
/// Gaussian splat scenes' Gaussians (3D Gaussian Splatting, Kerbl et al. 2023): anisotropic 3D
/// Gaussians with an opacity and a view-dependent colour, kept as their files mean them (the
/// opacity through the sigmoid, scales through exp, the quaternion unit; colours as spherical
/// harmonics' coefficients, evaluated per view). The files: mesh/io/gaussian_cloud.hpp.

#include <vector>

#include "core/geometry/linalg.hpp"
#include "mesh/data/point_cloud.hpp"

namespace splat {

/// The degree-0 spherical harmonic, 1 / (2 sqrt(pi)): a colour is C0 f_dc + 0.5 at degree 0.
constexpr double kShC0 = 0.28209479177387814;

struct GaussianCloud {
  std::vector<Vec3f> position;
  std::vector<Vec3f> scale;               ///< standard deviations along the local axes (> 0)
  std::vector<Eigen::Vector4f> rotation;  ///< unit quaternion (w, x, y, z)
  std::vector<float> opacity;             ///< in [0, 1]
  int sh_degree = 0;                      ///< 0 to 3
  /// (degree + 1)^2 coefficients a channel, Gaussian by Gaussian, coefficient by coefficient,
  /// then R, G, B: sh[(i K + k) 3 + c]; k = 0 is f_dc.
  std::vector<float> sh;
  /// Mip-Splatting's 3D filter, a standard deviation a Gaussian (its PLY's `filter_3D`); empty
  /// where the file has none. Applied by the `mip` filter (splat/gaussians/gaussian_filter.hpp).
  std::vector<float> filter_3d;
  size_t size() const { return position.size(); }
  int coefficients() const { return (sh_degree + 1) * (sh_degree + 1); }
};

/// Flat Gaussians from surfels (`splat points --gaussians`): one a surfel, its mean the surfel's
/// centre, its axes the surfel's tangent frame and normal (surfel_frame), standard deviations
/// radius / 3 across (about two thirds of the spacing: neighbours overlap so that coverage is whole)
/// and 1/100 of that along the normal, opacity 0.99, degree 0, its colour the surfel's
/// sRGB-encoded (3DGS composites display values).
GaussianCloud gaussians_from_surfels(const PointCloud& surfels);

}  // namespace splat
