/// Property tests of the texture-space kernels rho(du; J) themselves (docs/design.md section 3), as in
/// pbrt's filters_test: integral 1, zero past the support, reductions and rotation behaviour.

#include <doctest/doctest.h>

#include <Eigen/Cholesky>

#include "core/filters/filter_registry.hpp"
#include "core/filters/kernels.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

namespace {

Mat2 rotation(double a) {
  Mat2 r;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return r;
}

std::vector<Mat2> jacobians() {
  Mat2 shear;
  shear << 2.0, 1.5, -0.3, 1.2;
  return {Mat2::Identity(), Mat2::Identity() * 0.5, Vec2(3.0, 1.0).asDiagonal(),
          rotation(0.6) * Vec2(4.0, 1.0).asDiagonal() * rotation(-0.6), shear};
}

// Integral of rho over its bounding box (midpoint rule, h = 1/32 texel); also checks that
// rho is zero on a ring just outside the box.
template <class K>
std::pair<double, double> integral_and_outside(const K& k, const Mat2& j) {
  const auto fp = k.footprint(j);
  const Vec2 half = k.half_extent(fp);
  const double h = 1.0 / 32;
  double sum = 0;
  for (double s = -half.x() + h / 2; s < half.x(); s += h)
    for (double t = -half.y() + h / 2; t < half.y(); t += h)
      sum += k.weight(fp, static_cast<float>(s), static_cast<float>(t));
  double outside = 0;
  for (int a = 0; a < 360; ++a) {
    const double ang = a * M_PI / 180;
    const double s =
        1.01 * half.x() * std::cos(ang) / std::max(std::abs(std::cos(ang)), std::abs(std::sin(ang)));
    const double t =
        1.01 * half.y() * std::sin(ang) / std::max(std::abs(std::cos(ang)), std::abs(std::sin(ang)));
    outside = std::max(
        outside, std::abs(static_cast<double>(k.weight(fp, static_cast<float>(s), static_cast<float>(t)))));
  }
  return {sum * h * h, outside};
}

auto sinc3 = std::make_shared<WindowedSinc>(3, Window::lanczos);

}  // namespace

namespace splat::test {
// The kernel of the registry's filter K::name with its default parameters: tests go through the
// same factory as the tool.
template <class K>
K registry_kernel() {
  const auto filter = make_filter(kernel_spec<K>(), "test");
  return dynamic_cast<const KernelFilter<K>&>(*filter).kernel();
}
}  // namespace splat::test

TEST_CASE_TEMPLATE_DEFINE("every kernel integrates to 1 and is zero past its support", K, kernel_properties) {
  const K kernel = test::registry_kernel<K>();
  for (const Mat2& j : jacobians()) {
    CAPTURE(to_string(j));
    auto [integral, outside] = integral_and_outside(kernel, j);
    // Tolerance: the midpoint rule on kernels with kinks (tent, box edges, the EWA cut) at h = 1/32.
    CHECK(integral == doctest::Approx(1.0).epsilon(2e-3));
    CHECK(outside == 0.0);
  }
}
TEST_CASE_TEMPLATE_APPLY(kernel_properties, SplatKernels);

TEST_CASE("jsinc equals jsinc-aniso for axis-aligned J") {
  JsincKernel js{sinc3, FootprintRule::rows};
  JsincAnisoKernel ja{sinc3};
  for (Mat2 j : {Mat2(Vec2(3.0, 1.5).asDiagonal()), Mat2(Vec2(0.5, 2.0).asDiagonal()),
                 Mat2(Vec2(-2.0, 4.0).asDiagonal())}) {
    const auto fs = js.footprint(j);
    const auto fa = ja.footprint(j);
    double worst = 0;
    for (double s = -8; s <= 8; s += 0.37)
      for (double t = -8; t <= 8; t += 0.41)
        worst = std::max(
            worst,
            std::abs(static_cast<double>(js.weight(fs, static_cast<float>(s), static_cast<float>(t)) -
                                         ja.weight(fa, static_cast<float>(s), static_cast<float>(t)))));
    CHECK(worst < 1e-6);
  }
}

TEST_CASE("jsinc-aniso turns with a rotated J, jsinc does not") {
  // J' = R J rotates the footprint in texture space: a kernel that follows the footprint
  // satisfies rho(R du; R J) = rho(du; J).
  JsincKernel js{sinc3, FootprintRule::rows};
  JsincAnisoKernel ja{sinc3};
  const Mat2 j = Vec2(4.0, 1.0).asDiagonal();
  const Mat2 r = rotation(M_PI / 4);
  const auto fa0 = ja.footprint(j), fa1 = ja.footprint(r * j);
  const auto fs0 = js.footprint(j), fs1 = js.footprint(r * j);
  double aniso_worst = 0, jsinc_worst = 0;
  for (double s = -6; s <= 6; s += 0.25)
    for (double t = -6; t <= 6; t += 0.25) {
      const Vec2 du(s, t), rdu = r * du;
      const float fx = static_cast<float>(rdu.x()), fy = static_cast<float>(rdu.y());
      aniso_worst =
          std::max(aniso_worst,
                   std::abs(static_cast<double>(ja.weight(fa1, fx, fy) - ja.weight(fa0, static_cast<float>(s),
                                                                                   static_cast<float>(t)))));
      jsinc_worst =
          std::max(jsinc_worst,
                   std::abs(static_cast<double>(js.weight(fs1, fx, fy) - js.weight(fs0, static_cast<float>(s),
                                                                                   static_cast<float>(t)))));
    }
  const double peak = ja.weight(fa0, 0, 0);
  CHECK(aniso_worst < 1e-4 * peak);
  CHECK(jsinc_worst > 0.2 * peak);  // jsinc blurs the rotated footprint's bounding box instead
  // And jsinc's rotated footprint is the bounding box: sigma = (4 + 1)/sqrt 2 on both axes.
  CHECK(fs1.sigma_s == doctest::Approx(5 / std::sqrt(2.0)));
  CHECK(fs1.sigma_t == doctest::Approx(5 / std::sqrt(2.0)));
}

TEST_CASE("EWA weight is the normalized Gaussian of covariance (J J^T + I)/4") {
  EwaKernel k{std::make_shared<GaussianTable>(2.0), 2.0, 0.0, false};
  Mat2 j;
  j << 2, 0.5, 0, 1;
  const auto fp = k.footprint(j);
  const Mat2 v = ewa_covariance(j);
  const Vec2 du(0.7, -0.4);
  const double q = du.dot(v.inverse() * du);
  const double expected = std::exp(-q / 2) / (2 * M_PI * std::sqrt(v.determinant()) * (1 - std::exp(-2.0)));
  CHECK(k.weight(fp, 0.7f, -0.4f) == doctest::Approx(expected).epsilon(1e-4));
  // Cut at Mahalanobis radius 2.
  const Vec2 e = v.llt().matrixL() * Vec2(2.01, 0);
  CHECK(k.weight(fp, static_cast<float>(e.x()), static_cast<float>(e.y())) == 0.0f);
  // Tapered (the default): the value at the cut subtracted, renormalized by the exact mass.
  EwaKernel t{std::make_shared<GaussianTable>(2.0), 2.0, 0.0, true};
  const auto ft = t.footprint(j);
  const double tapered = (std::exp(-q / 2) - std::exp(-2.0)) /
                         (2 * M_PI * std::sqrt(v.determinant()) * (1 - 3 * std::exp(-2.0)));
  CHECK(t.weight(ft, 0.7f, -0.4f) == doctest::Approx(tapered).epsilon(1e-3));
}

TEST_CASE(
    "EWA weight of a thin ellipse along its major axis: the float conic's rounding below 0 reads as 0") {
  // A surfel seen nearly edge-on: 20000 units per pixel along one axis, 0.5 across. Within 1000
  // units of its center along the major axis q is below 0.01, while the conic's three float
  // terms reach 3e5, rounded to 1/32: they cancel to a q within a few 1/32 of it, often below 0,
  // where the table lookup stood before the table.
  EwaKernel k{std::make_shared<GaussianTable>(2.0), 2.0, 0.0, true};
  const double a = 0.2;
  Mat2 r, j;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  j = r * Vec2(20000, 0.5).asDiagonal() * r.transpose();
  const auto fp = k.footprint(j);
  const Mat2 v_inv = ewa_covariance(j).inverse();
  const double peak = k.weight(fp, 0, 0);
  int below_zero = 0;
  double worst = 0;
  for (int step = 1; step <= 200; ++step) {
    const Vec2 du = 5.0 * step * Vec2(std::cos(a), std::sin(a));
    const float ds = static_cast<float>(du.x()), dt = static_cast<float>(du.y());
    below_zero += fp.q11 * ds * ds + 2 * fp.q12 * ds * dt + fp.q22 * dt * dt < 0;
    const double q = du.dot(v_inv * du);
    const double expected = (std::exp(-q / 2) - std::exp(-2.0)) / (1 - std::exp(-2.0)) * peak;
    worst = std::max(worst, std::abs(k.weight(fp, ds, dt) - expected) / peak);
  }
  MESSAGE("float conic below 0 at " << below_zero << " of 200 offsets; worst error " << worst
                                    << " of the peak");
  CHECK(below_zero > 0);  // the case is met
  CHECK(worst < 2e-2);    // q's rounding: 1/32 in q is 1.6% in exp(-q / 2)
}

TEST_SUITE_END();
