/// Tests over every entry of the filter registry, through the same factory the tool uses.

#include <doctest/doctest.h>

#include <cstring>
#include <mutex>

#include "core/measure/metrics.hpp"
#include "helpers.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

namespace {

std::vector<std::string> all_filters() {
  std::vector<std::string> names;
  for (const auto& e : filter_registry().entries()) names.push_back(e.name);
  return names;
}

Mat2 rotated_aniso() {
  const double a = 0.5;
  Mat2 r;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return r * Vec2(3.0, 1.2).asDiagonal() * r.transpose();
}

}  // namespace

TEST_CASE("every filter: the impulse response is zero past the support and integrates to 1") {
  // The weight a normalized lattice filter gives texel k, as a function of the lookup point u,
  // integrates to exactly 1 over u (the weights sum to 1 at every u and the lattice is shift
  // invariant), so the quadrature checks each filter's normalization and support together.
  const int n = 64, k = 32;
  Texture impulse(test::impulse_image(n, n, k, k), Address::border);
  for (const std::string& name : all_filters()) {
    auto filter = make_filter(name == "supersample" ? "supersample:n=4" : name, "test");
    filter->prepare(impulse);
    for (const Mat2& j : {Mat2(Mat2::Identity()), Mat2(Mat2::Identity() * 2.0), rotated_aniso()}) {
      CAPTURE(name);
      CAPTURE(to_string(j));
      const Vec2 center(k + 0.5, k + 0.5);
      // 20 texels away every support here has ended (the widest: jsinc, 3 lobes x 3 texels x sqrt 2).
      for (Vec2 far : {Vec2(20, 0), Vec2(0, -20), Vec2(15, 15)}) {
        const Rgba c = filter->lookup(impulse, center + far, j);
        CHECK(std::abs(c.r) < 1e-6);
      }
      const double h = 0.25, span = 14;
      double integral = 0;
      for (double s = -span + h / 2; s < span; s += h)
        for (double t = -span + h / 2; t < span; t += h)
          integral += filter->lookup(impulse, center + Vec2(s, t), j).r;
      CHECK(integral * h * h == doctest::Approx(1.0).epsilon(0.02));
    }
  }
}

TEST_CASE("every filter: a constant texture gives that constant at any footprint") {
  Image img(64, 48, {0.3f, 0.6f, 0.9f, 1.0f});
  for (Address address : {Address::clamp, Address::wrap}) {
    Texture texture(img, address);
    for (const std::string& name : all_filters()) {
      auto filter = make_filter(name == "supersample" ? "supersample:n=4" : name, "test");
      filter->prepare(texture);
      for (const Mat2& j : {Mat2(Mat2::Identity()), Mat2(Mat2::Identity() * 0.3), rotated_aniso(),
                            Mat2(Vec2(40.0, 25.0).asDiagonal())}) {
        for (Vec2 u : {Vec2(10.3, 20.7), Vec2(0.2, 47.9), Vec2(63.5, 0.5)}) {
          CAPTURE(name);
          CAPTURE(to_string(address));
          CAPTURE(to_string(j));
          const Rgba c = filter->lookup(texture, u, j);
          CHECK(c.r == doctest::Approx(0.3).epsilon(1e-4));
          CHECK(c.g == doctest::Approx(0.6).epsilon(1e-4));
          CHECK(c.b == doctest::Approx(0.9).epsilon(1e-4));
        }
      }
    }
  }
}

TEST_CASE("identity warps reproduce the input (>= 60 dB) and whole-pixel shifts are exact") {
  const Image in = test::noise_image(64, 48);
  for (const std::string name : {"jsinc", "jsinc-aniso", "tent", "box", "trilinear"}) {
    CAPTURE(name);
    const Image same = test::warp(in, Homography(), name, 64, 48);
    CHECK(psnr(same, in) >= 60.0);
    CHECK(test::max_abs_diff(same, in) < 1e-5);
    // Output pixel x shows input pixel x + 1 (the map is output -> input).
    const Image shifted = test::warp(in, test::affine(Mat2::Identity(), Vec2(1, -2)), name, 64, 48);
    double worst = 0;
    for (int y = 2; y < 48; ++y)
      for (int x = 0; x < 63; ++x)
        for (int c = 0; c < 4; ++c)
          worst = std::max(worst, std::abs(double(shifted.at(x, y)[c]) - in.at(x + 1, y - 2)[c]));
    CHECK(worst < 1e-5);
  }
}

TEST_CASE("every filter: output is bitwise identical for 1 and 2 threads") {
  const Image in = test::noise_image(96, 96, 7);
  Mat3 m;
  m << 1.7, 0.4, 3, -0.2, 2.2, 1, 0.001, 0.004, 1;
  for (const std::string& name : all_filters()) {
    CAPTURE(name);
    const std::string spec = name == "supersample" ? "supersample:n=3" : name;
    const Image a = test::warp(in, Homography(m), spec, 80, 72, Address::border, 1);
    const Image b = test::warp(in, Homography(m), spec, 80, 72, Address::border, 2);
    CHECK(std::memcmp(a.data(), b.data(), a.pixel_count() * sizeof(Rgba)) == 0);
  }
}

TEST_CASE("every filter: tile by tile (render_backward_tiles) gives render_backward's pixels and counts") {
  // The tiles are filtered into images of their own; filters still see output coordinates (the
  // supersampler's jitter hashes them), so nothing may move by a bit. 80 x 72 leaves part tiles.
  Texture texture(test::noise_image(96, 96, 3), Address::border);
  Mat3 m;
  m << 1.7, 0.4, 3, -0.2, 2.2, 1, 0.001, 0.004, 1;
  const HomographyMap map{Homography(m)};
  for (const std::string& name : all_filters()) {
    CAPTURE(name);
    auto filter = make_filter(name == "supersample" ? "supersample:n=3" : name, "test");
    filter->prepare(texture);
    const BackwardResult whole = render_backward(texture, map, *filter, 80, 72, 2);
    Image tiled(80, 72, Rgba{-1, -1, -1, -1});
    int tiles = 0;
    std::mutex lock;
    const FilterStats stats =
        render_backward_tiles(texture, map, *filter, 80, 72, 2, [&](const Tile& t, const Image& pixels) {
          REQUIRE(pixels.width() == t.width());
          REQUIRE(pixels.height() == t.height());
          for (int y = 0; y < t.height(); ++y)
            for (int x = 0; x < t.width(); ++x) tiled.at(t.x0 + x, t.y0 + y) = pixels.at(x, y);
          std::lock_guard<std::mutex> g(lock);
          ++tiles;
        });
    CHECK(tiles == 3 * 3);
    CHECK(std::memcmp(whole.image.data(), tiled.data(), tiled.pixel_count() * sizeof(Rgba)) == 0);
    CHECK(stats.lookups == whole.stats.lookups);
    CHECK(stats.texels == whole.stats.texels);
    CHECK(stats.invalid == whole.stats.invalid);
  }
}

TEST_CASE("pixels beyond the horizon get the border value and are counted, never NaN") {
  Texture texture(Image(32, 32, {1, 1, 1, 1}), Address::clamp);
  Mat3 m;
  m << 1, 0, 0, 0, 1, 0, 0, 0.1, -2;  // w = 0.1 (y + 1/2) - 2 <= 0 for the first 20 rows
  auto filter = make_filter("jsinc", "test");
  BackwardResult r = render_backward(texture, HomographyMap(Homography(m)), *filter, 16, 40, 2);
  CHECK(r.stats.invalid == 16 * 20);
  CHECK(r.stats.lookups == 16 * 40);
  for (size_t i = 0; i < r.image.pixel_count(); ++i) REQUIRE(std::isfinite(r.image.data()[i].r));
  CHECK(r.image.at(3, 5).r == 0.0f);
  CHECK(r.image.at(3, 30).r == doctest::Approx(1.0f));
}

TEST_CASE("max_footprint moves wide footprints to a pyramid level, and the stats say so") {
  Texture texture(test::noise_image(256, 256), Address::wrap);
  auto filter = make_filter("jsinc:max_footprint=4", "test");
  // Minification 10: above the budget of 4 texels per axis.
  BackwardResult r = render_backward(texture, HomographyMap(test::affine(Mat2::Identity() * 10, Vec2(0, 0))),
                                     *filter, 16, 16, 1);
  CHECK(r.stats.footprint_caps == 256);
  BackwardResult exact = render_backward(
      texture, HomographyMap(test::affine(Mat2::Identity() * 3, Vec2(0, 0))), *filter, 16, 16, 1);
  CHECK(exact.stats.footprint_caps == 0);
}

TEST_SUITE_END();
