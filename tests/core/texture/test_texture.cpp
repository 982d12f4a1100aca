#include <doctest/doctest.h>

#include "core/texture/texture.hpp"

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

TEST_CASE("addressing: mirror turns every other copy over, and each axis has its own mode") {
  const int expected[] = {1, 0, 0, 1, 2, 3, 3, 2, 1, 0, 0, 1};  // indices -2 .. 9 of a size of 4
  for (int i = -2; i < 10; ++i) CHECK(resolve_index(i, 4, Address::mirror) == expected[i + 2]);
  CHECK(resolve_index(-8, 4, Address::mirror) == 0);  // a whole period (8) away
  CHECK(resolve_index(15, 4, Address::mirror) == 0);
  Image img(4, 2);
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 4; ++i) img.at(i, j) = {static_cast<float>(i), static_cast<float>(j), 0, 1};
  const Texture t(img, Addressing(Address::mirror, Address::border));
  CHECK(t.level(0).fetch(-1, 1, t.address()).r == 0.0f);  // mirrored along s ...
  CHECK(t.level(0).fetch(5, 0, t.address()).r == 2.0f);
  CHECK(t.level(0).fetch(1, 2, t.address()).a == 0.0f);  // ... border along t
  CHECK(to_string(t.address()) == "[mirror, border]");
  CHECK(to_string(Addressing(Address::wrap)) == "wrap");
  CHECK(parse_addressing("mirror,clamp", "test") == Addressing(Address::mirror, Address::clamp));
  CHECK(parse_addressing("wrap", "test") == Addressing(Address::wrap));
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

TEST_CASE(
    "the first constant level: a checker of 8-texel squares is one grey from level 4, a ramp only at its "
    "top") {
  Image checker(64, 64), ramp(64, 64), flat(64, 64);
  for (int j = 0; j < 64; ++j)
    for (int i = 0; i < 64; ++i) {
      const float v = ((i / 8 + j / 8) % 2) ? 1.0f : 0.0f;
      checker.at(i, j) = {v, v, v, 1};
      ramp.at(i, j) = {static_cast<float>(i), 0, 0, 1};
      flat.at(i, j) = {0.25f, 0.5f, 0.75f, 1};
    }
  const Texture c(checker, Address::wrap), r(ramp, Address::wrap), f(flat, Address::wrap);
  CHECK(c.first_constant_level() == 4);
  CHECK(c.level(3).at(0, 0).r == 0.0f);  // level 3: each texel one square
  CHECK(c.level(3).at(1, 0).r == 1.0f);
  CHECK(c.level(4).at(2, 3).r == 0.5f);
  CHECK(r.first_constant_level() == 6);  // 64 -> 1 in six halvings: the top
  CHECK(f.first_constant_level() == 0);
  CHECK(f.is_uniform());
}

TEST_SUITE_END();
