#pragma once
/// The Gaussians' preparation (docs/gaussians.md): each one's screen footprint by 3DGS's affine
/// projection S' = J W S W^T J^T, its screen-space filter, the pixels it reaches and its colour
/// from spherical harmonics of degree 0 to 3. The projection and the harmonics run in SIMD lanes
/// of Gaussians; the filter and the cull, per Gaussian. Internal to render_gaussians.cpp.

#include <cstddef>
#include <cstdint>

#include "core/base/cpu_dispatch.hpp"
#include "core/geometry/linalg.hpp"
#include "mesh/data/gaussian_cloud.hpp"
#include "splat/gaussians/gaussian_filter.hpp"

namespace splat {

/// One Gaussian ready to composite: its screen footprint, colour and the pixels it reaches.
struct Projected {
  Vec2 mean;
  double depth = 0;
  Mat2 cov;    ///< S' before the filter
  Mat2 conic;  ///< the inverse of the filtered S' (dilate, none)
  Mat2 axes;   ///< analytic: S''s eigenvectors (columns), and the standard deviations along them
  Vec2 sigma = Vec2::Zero();
  double opacity = 0;  ///< with the filter's compensation (dilate)
  Vec3f color;
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< pixels [x0, x1) x [y0, y1) it reaches
};

/// The Gaussian in the world, for the ray model's rays alone.
struct WorldGaussian {
  Vec3 mean;
  Mat3 cov;
  double least_power;  ///< ln(1 / (255 o)): below it o exp(power) < 1/255
};

/// What the projection of one object's Gaussians takes from the scene: the object's placement
/// (x_world = R (s x) + t), the camera, and the filter.
struct ProjectionFrame {
  Mat3 object_rotation = Mat3::Identity();
  double object_scale = 1;
  Vec3 translate = Vec3::Zero();
  Mat3 camera_rotation = Mat3::Identity();  ///< world to camera (rows: right, up, back)
  Vec3 eye = Vec3::Zero();
  double fx = 1, fy = 1, cx = 0, cy = 0;
  double near = 0.01;
  int width = 0, height = 0;
  GaussianFilter filter;
  bool rays = false;  ///< the ray model: each kept Gaussian's WorldGaussian too
};

/// Gaussians [begin, end) of `g`: kept[i] says whether Gaussian i is in front of the near plane
/// with a footprint that reaches the image, and then slots[i] (and world[i] for rays) holds it.
/// The same values on every instruction set (SPLAT_ISA=portable included).
void project_gaussians(const GaussianCloud& g, const ProjectionFrame& frame, size_t begin, size_t end,
                       Projected* slots, WorldGaussian* world, uint8_t* kept);

using ProjectGaussiansFn = void (*)(const GaussianCloud&, const ProjectionFrame&, size_t, size_t, Projected*,
                                    WorldGaussian*, uint8_t*);
extern const CpuDispatch<ProjectGaussiansFn> project_gaussians_builds;  ///< 2 lanes (SSE2) and 4 (AVX2)

/// 3DGS's radius: 3 standard deviations along the major axis, the eigenvalue floored at
/// mid + sqrt(0.1).
double radius_of(const Mat2& c);

}  // namespace splat
