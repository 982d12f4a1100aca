#include <doctest/doctest.h>

#include "core/texture.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

TEST_CASE("addressing: border reads -1, clamp the edge, wrap the period") {
  CHECK(resolve_index(-1, 8, Address::border) == -1);
  CHECK(resolve_index(8, 8, Address::border) == -1);
  CHECK(resolve_index(-3, 8, Address::clamp) == 0);
  CHECK(resolve_index(11, 8, Address::clamp) == 7);
  CHECK(resolve_index(-1, 8, Address::wrap) == 7);
  CHECK(resolve_index(-9, 8, Address::wrap) == 7);
  CHECK(resolve_index(17, 8, Address::wrap) == 1);
  CHECK(resolve_index(5, 8, Address::border) == 5);
}

TEST_CASE("the pyramid box-averages 2x2 blocks down to 1x1, keeping the mean") {
  Image img(8, 4);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 8; ++i) img.at(i, j) = {static_cast<float>(i + 8 * j), 0, 0, 1};
  Texture t(img, Address::clamp);
  CHECK(t.level_count() == 4);  // 8x4, 4x2, 2x1, 1x1
  CHECK(t.level(1).width == 4);
  CHECK(t.level(1).height == 2);
  CHECK(t.level(1).scale_s == 2.0);
  CHECK(t.level(1).at(0, 0).r == doctest::Approx((0 + 1 + 8 + 9) / 4.0));
  CHECK(t.level(3).at(0, 0).r == doctest::Approx(15.5));
  CHECK(t.level(3).width == 1);
  CHECK(t.level(3).height == 1);
}

TEST_SUITE_END();
