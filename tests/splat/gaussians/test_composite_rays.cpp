/// The ray compositor's reach (splat/gaussians/composite_rays.hpp, ray_reach): every pixel whose
/// ray takes a part of a Gaussian under the jacobian filter lies inside the ellipse it is binned
/// by, on a narrow and a wide camera, square and anisotropic pixels, near and far Gaussians; and
/// without the prefilter the ellipse is the exact image of the Gaussian's ellipsoid (tight).

#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "splat/gaussians/composite_rays.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

namespace {

// The jacobian filter's exponent at the pixel centre x of Gaussian g, as composite_ray_tile
// computes it, in double: -m^T F^-1 m / 2 with F the ray's marginal grown by v t^2 M1.
double ray_power(const RayGaussian& g, const PixelRay& r, double variance) {
  Mat3 s;
  s << g.s6[0], g.s6[3], g.s6[4], g.s6[3], g.s6[1], g.s6[5], g.s6[4], g.s6[5], g.s6[2];
  const double t = r.r.dot(g.to_mean);
  if (!(t > 0)) return -INFINITY;
  Eigen::Matrix<double, 3, 2> basis;
  basis << r.e1, r.e2;
  const Vec2 m(r.e1.dot(g.to_mean), r.e2.dot(g.to_mean));
  const Mat2 f = basis.transpose() * s * basis + variance * t * t * r.m1;
  return -0.5 * m.dot(f.inverse() * m);
}

bool inside(const RayReach& r, double x, double y) {
  const double dx = x - r.cx, dy = y - r.cy;
  return r.qa * dx * dx + r.qb * dx * dy + r.qc * dy * dy <= 1 + 1e-6;
}

}  // namespace

TEST_CASE(
    "ray_reach: every pixel a Gaussian's ray reaches lies in its ellipse, which is tight without a "
    "prefilter") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const auto& [fov, fx] : {std::pair{40.0, 0.0}, std::pair{110.0, 0.0}, std::pair{60.0, 120.0}}) {
    CameraSpec spec;
    spec.eye = Vec3(0.3, 0.2, 3), spec.target = Vec3(0, 0, 0), spec.fov_y_deg = fov;
    spec.width = 96, spec.height = 72, spec.fx = fx;
    const Camera camera(spec, "test");
    const Vec3 forward = (spec.target - spec.eye).normalized();
    int reached = 0, outside = 0, bounded = 0;
    double exact_inside = 0, exact_reached = 0;
    for (int k = 0; k < 300; ++k) {
      // Means in and beside the view, at 0.5 to 5 units; rotated anisotropic covariances.
      const Vec3 mean =
          spec.eye + forward * (0.5 + 4.5 * (u(rng) + 1) / 2) + Vec3(u(rng), u(rng), u(rng)) * 1.2;
      const Vec3 sd(0.02 + 0.2 * std::abs(u(rng)), 0.01 + 0.1 * std::abs(u(rng)),
                    0.002 + 0.05 * std::abs(u(rng)));
      const Mat3 rot =
          Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
      const Mat3 cov = rot * sd.cwiseAbs2().asDiagonal() * rot.transpose();
      RayGaussian g{};
      g.to_mean = mean - spec.eye;
      g.s6[0] = cov(0, 0), g.s6[1] = cov(1, 1), g.s6[2] = cov(2, 2), g.s6[3] = cov(0, 1), g.s6[4] = cov(0, 2),
      g.s6[5] = cov(1, 2);
      g.opacity = 0.05 + 0.9 * (u(rng) + 1) / 2;
      g.least_power = std::log(1 / (255 * g.opacity));
      for (const double variance : {1.0 / 12, 0.0}) {
        const RayReach r = ray_reach(g, camera, variance);
        bounded += r.ellipse;
        for (int y = 0; y < spec.height; ++y)
          for (int x = 0; x < spec.width; ++x) {
            const PixelRay ray = pixel_ray(camera, Vec2(x + 0.5, y + 0.5));
            const bool takes = ray_power(g, ray, variance) >= g.least_power;
            if (!r.ellipse) continue;
            const bool in = inside(r, x + 0.5, y + 0.5);
            reached += takes, outside += takes && !in;
            if (variance == 0) exact_inside += in, exact_reached += takes && in;
          }
      }
    }
    CAPTURE(fov);
    CAPTURE(fx);
    MESSAGE("fov " << fov << ": " << reached << " pixels reached, " << outside << " outside; bounded "
                   << bounded << " of 600; without a prefilter " << exact_reached << " of " << exact_inside
                   << " inside reach");
    CHECK(outside == 0);
    CHECK(reached > 10000);                        // the test looks at many reached pixels ...
    CHECK(bounded > 400);                          // ... of mostly bounded images
    CHECK(exact_reached >= 0.999 * exact_inside);  // the image of the ellipsoid, exactly
  }
}

TEST_SUITE_END();
