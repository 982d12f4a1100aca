#include <doctest/doctest.h>

#include "core/base/error.hpp"
#include "core/geometry/homography.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

namespace {
Homography perspective() {
  Mat3 h;
  h << 0.9, 0.2, 10, -0.1, 1.3, 5, 0.0004, 0.0011, 1;
  return Homography(h);
}
}  // namespace

TEST_CASE("the analytic Jacobian (Eq. 2) matches central differences of Eq. 1") {
  const Homography h = perspective();
  const double e = 1e-4;
  for (Vec2 x : {Vec2(0.5, 0.5), Vec2(100.25, 37.5), Vec2(511.5, 300.75)}) {
    const Mat2 j = h.jacobian(x);
    const Vec2 ds = (h.map(x + Vec2(e, 0)).u - h.map(x - Vec2(e, 0)).u) / (2 * e);
    const Vec2 dt = (h.map(x + Vec2(0, e)).u - h.map(x - Vec2(0, e)).u) / (2 * e);
    CHECK(j(0, 0) == doctest::Approx(ds.x()).epsilon(1e-7));
    CHECK(j(1, 0) == doctest::Approx(ds.y()).epsilon(1e-7));
    CHECK(j(0, 1) == doctest::Approx(dt.x()).epsilon(1e-7));
    CHECK(j(1, 1) == doctest::Approx(dt.y()).epsilon(1e-7));
  }
}

TEST_CASE("the 4-point fit reproduces a known homography") {
  const Homography h = perspective();
  std::array<Vec2, 4> from = {Vec2(0, 0), Vec2(640, 0), Vec2(640, 480), Vec2(0, 480)};
  std::array<Vec2, 4> to;
  for (int i = 0; i < 4; ++i) to[i] = h.map(from[i]).u;
  const Homography fit = Homography::fit(from, to, "test");
  CHECK((fit.matrix() - h.matrix()).cwiseAbs().maxCoeff() < 1e-9);
  for (Vec2 x : {Vec2(17, 33), Vec2(600, 400)}) CHECK((fit.map(x).u - h.map(x).u).norm() < 1e-8);
  // And the inverse undoes it.
  const Vec2 x(123.4, 56.7);
  CHECK((h.inverse().map(h.map(x).u).u - x).norm() < 1e-9);
}

TEST_CASE("singular and malformed homographies are usage errors") {
  CHECK_THROWS_WITH_AS(Homography::parse("1 2 3 2 4 6 0 0 1", "--homography"),
                       "--homography: homography is singular (it maps the plane onto a line or a point)",
                       UsageError);
  CHECK_THROWS_WITH_AS(Homography::parse("1 0 0 0 1 0 0 0", "--homography"),
                       "--homography: a homography takes 9 numbers, got 8", UsageError);
  CHECK_THROWS_WITH_AS(Homography::parse("1 0 0 0 x 0 0 0 1", "--homography"),
                       "--homography: 'x' is not a number", UsageError);
  CHECK_THROWS_AS(Homography::parse("1 0 0 0 1 0 0 0 nan", "--homography"), UsageError);
  std::array<Vec2, 4> collinear = {Vec2(0, 0), Vec2(1, 1), Vec2(2, 2), Vec2(3, 3)};
  std::array<Vec2, 4> square = {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)};
  CHECK_THROWS_AS(Homography::fit(collinear, square, "--corners"), UsageError);
  CHECK(Homography::parse("1,0,0, 0,1,0, 0,0,1", "x").matrix() == Mat3::Identity());
}

TEST_SUITE_END();
