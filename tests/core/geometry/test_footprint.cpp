#include <doctest/doctest.h>

#include <Eigen/Cholesky>
#include <Eigen/SVD>

#include "core/geometry/footprint.hpp"
#include "core/geometry/polygon.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

TEST_CASE("Eq. 3 extents: rows of |J| by default, columns as printed, never below 1 texel") {
  Mat2 j;
  j << 3, -1, 0.5, 2;
  AxisFootprint r = axis_footprint(j, FootprintRule::rows);
  CHECK(r.sigma_s == doctest::Approx(4.0));
  CHECK(r.sigma_t == doctest::Approx(2.5));
  AxisFootprint c = axis_footprint(j, FootprintRule::columns);
  CHECK(c.sigma_s == doctest::Approx(3.5));
  CHECK(c.sigma_t == doctest::Approx(3.0));
  AxisFootprint small = axis_footprint(Mat2::Identity() * 0.25, FootprintRule::rows);
  CHECK(small.sigma_s == 1.0);
  CHECK(small.sigma_t == 1.0);
  // For an axis-aligned (diagonal) J the two readings agree.
  Mat2 d = Vec2(2.5, 0.7).asDiagonal();
  CHECK(axis_footprint(d, FootprintRule::rows).sigma_s == axis_footprint(d, FootprintRule::columns).sigma_s);
}

TEST_CASE("principal footprint equals Eigen's SVD: singular values and left singular vectors") {
  for (double angle : {0.0, 0.3, 1.1, 2.5}) {
    for (Vec2 s : {Vec2(4, 1), Vec2(1, 1), Vec2(0.5, 3), Vec2(7, 0.2)}) {
      const double c = std::cos(angle), sn = std::sin(angle);
      Mat2 rot;
      rot << c, -sn, sn, c;
      Mat2 other;
      other << 0.8, -0.6, 0.6, 0.8;
      const Mat2 j = rot * s.asDiagonal() * other;
      PrincipalFootprint p = principal_footprint(j);
      Eigen::JacobiSVD<Mat2> svd(j, Eigen::ComputeFullU);
      CHECK(p.s1 == doctest::Approx(svd.singularValues()(0)).epsilon(1e-9));
      CHECK(p.s2 == doctest::Approx(svd.singularValues()(1)).epsilon(1e-9));
      if (std::abs(p.s1 - p.s2) > 1e-6) {
        CHECK(std::abs(p.e1.dot(svd.matrixU().col(0))) == doctest::Approx(1.0).epsilon(1e-9));
      }
      CHECK(p.e1.dot(p.e2) == doctest::Approx(0.0));
    }
  }
}

TEST_CASE("EWA covariance is (J J^T + I) / 4") {
  Mat2 j;
  j << 2, 1, -0.5, 3;
  Mat2 v = ewa_covariance(j);
  CHECK(v(0, 0) == doctest::Approx((4 + 1 + 1) / 4.0));
  CHECK(v(0, 1) == doctest::Approx((2 * -0.5 + 1 * 3) / 4.0));
  CHECK(v(1, 0) == doctest::Approx(v(0, 1)));
  CHECK(v(1, 1) == doctest::Approx((0.25 + 9 + 1) / 4.0));
  // The identity map: a Gaussian of variance 1/4 (pixel) plus 1/4 (texel).
  CHECK(ewa_covariance(Mat2::Identity()).isApprox(Mat2::Identity() * 0.5));
}

TEST_CASE("the scales of A^-1 from A's invariants are principal_footprint's of the inverse") {
  // A rotation, a scale, a rotation: known singular values, from isotropic to 1e4 : 1.
  double worst = 0;
  for (const double aspect : {1.0, 1.0001, 1.5, 30.0, 1e4})
    for (const double turn : {0.0, 0.3, 1.1, 2.9})
      for (const double skew : {0.0, 0.7, -1.3}) {
        auto rotation = [](double t) {
          Mat2 r;
          r << std::cos(t), -std::sin(t), std::sin(t), std::cos(t);
          return r;
        };
        const Mat2 a = rotation(turn) * Vec2(0.8 * aspect, 0.8).asDiagonal() * rotation(skew);
        const FootprintScales f = inverse_scales(a);
        CHECK(f.s1 == doctest::Approx(1 / 0.8).epsilon(1e-12));
        CHECK(f.s2 == doctest::Approx(1 / (0.8 * aspect)).epsilon(1e-12));
        const PrincipalFootprint p = principal_footprint(a.inverse());
        worst = std::max({worst, std::abs(f.s1 - p.s1) / p.s1, std::abs(f.s2 - p.s2) / p.s2});
      }
  // principal_footprint's s2 cancels (mean - d) at 1e4 : 1; these do not.
  CHECK(worst < 1e-7);
}

TEST_CASE("a convex polygon cut by half-planes keeps the part inside, with its exact area") {
  ConvexPolygon<8> square;
  for (const Vec2& c : {Vec2(0, 0), Vec2(2, 0), Vec2(2, 2), Vec2(0, 2)}) square.push(c);
  CHECK(area(square) == doctest::Approx(4).epsilon(1e-15));
  // Across a corner: x + y <= 1 leaves the triangle (0,0), (1,0), (0,1), of area 1/2.
  const ConvexPolygon<8> corner = clip(square, [](const Vec2& u) { return 1 - u.x() - u.y(); });
  CHECK(corner.n == 3);
  CHECK(area(corner) == doctest::Approx(0.5).epsilon(1e-15));
  // Two parallel cuts, |x - y| <= 1: a hexagon, the square less two corners of area 1/2 each.
  ConvexPolygon<8> band = clip(square, [](const Vec2& u) { return 1 - (u.x() - u.y()); });
  band = clip(band, [](const Vec2& u) { return 1 + (u.x() - u.y()); });
  CHECK(band.n == 6);
  CHECK(area(band) == doctest::Approx(3).epsilon(1e-15));
  // Wholly outside: nothing is left.
  CHECK(clip(square, [](const Vec2& u) { return -1 - u.x(); }).n == 0);
}

TEST_SUITE_END();
