/// The metrics of docs/design.md section 7: PSNR, SSIM (Wang et al. 2004), the exact distance
/// transform, boundary pixels, and regions.

#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "core/measure/boundary.hpp"
#include "core/measure/comparison.hpp"
#include "core/measure/distance.hpp"
#include "core/measure/metrics.hpp"
#include "core/measure/ssim.hpp"
#include "helpers.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

namespace {

Image constant(int w, int h, float v) {
  return Image(w, h, Rgba{v, v, v, 1});
}

// SSIM by the direct formula: for every window position wholly inside the image, the weighted
// moments over the 11 x 11 window with the 2D Gaussian written out (not separated), then Eq. 13.
// Shares nothing with ssim_map but the definition.
double direct_ssim(const std::vector<float>& x, const std::vector<float>& y, int w, int h) {
  double g[11][11], sum = 0;
  for (int j = 0; j < 11; ++j)
    for (int i = 0; i < 11; ++i) sum += g[j][i] = std::exp(-((i - 5) * (i - 5) + (j - 5) * (j - 5)) / 4.5);
  const double c1 = 1e-4, c2 = 9e-4;
  double total = 0;
  int n = 0;
  for (int cy = 5; cy < h - 5; ++cy)
    for (int cx = 5; cx < w - 5; ++cx) {
      double mx = 0, my = 0, sxx = 0, syy = 0, sxy = 0;
      for (int j = 0; j < 11; ++j)
        for (int i = 0; i < 11; ++i) {
          const double wt = g[j][i] / sum, a = x[(cy + j - 5) * w + cx + i - 5],
                       b = y[(cy + j - 5) * w + cx + i - 5];
          mx += wt * a, my += wt * b;
        }
      for (int j = 0; j < 11; ++j)
        for (int i = 0; i < 11; ++i) {
          const double wt = g[j][i] / sum, a = x[(cy + j - 5) * w + cx + i - 5] - mx,
                       b = y[(cy + j - 5) * w + cx + i - 5] - my;
          sxx += wt * a * a, syy += wt * b * b, sxy += wt * a * b;
        }
      total += (2 * mx * my + c1) * (2 * sxy + c2) / ((mx * mx + my * my + c1) * (sxx + syy + c2));
      ++n;
    }
  return total / n;
}

}  // namespace

TEST_CASE("PSNR of a known MSE") {
  CHECK(psnr_from_mse(0.01) == doctest::Approx(20.0).epsilon(1e-12));
  CHECK(psnr_from_mse(1e-4) == doctest::Approx(40.0).epsilon(1e-12));
  CHECK(std::isinf(psnr_from_mse(0)));
  // R, G, B each off by 0.1 everywhere: MSE 0.01, 20 dB, in every region.
  const Comparison c = compare_images(constant(32, 24, 0.6f), constant(32, 24, 0.5f), {}, 4, Luma::rec709);
  CHECK(c.all.mse == doctest::Approx(0.01).epsilon(1e-6));
  CHECK(c.all.psnr == doctest::Approx(20.0).epsilon(1e-5));
  CHECK(c.all.pixels == 32 * 24);
  CHECK_FALSE(c.has_boundary);
}

TEST_CASE(
    "SSIM: identical images give 1, constants give the closed form, a noisy pair matches the direct "
    "formula") {
  const Image a = test::noise_image(48, 40, 7);
  const std::vector<float> la = luma_plane(a, Luma::rec709);
  const SsimMap same = ssim_map(la, la, 48, 40);
  CHECK(same.width == 38);
  CHECK(same.height == 30);
  CHECK(same.mean() == doctest::Approx(1.0).epsilon(1e-12));

  // Constant images a, b: variances vanish, so SSIM = (2ab + C1) / (a^2 + b^2 + C1).
  const std::vector<float> x(400, 0.5f), y(400, 0.25f);
  CHECK(ssim_map(x, y, 20, 20).mean() ==
        doctest::Approx((2 * 0.5 * 0.25 + 1e-4) / (0.25 + 0.0625 + 1e-4)).epsilon(1e-9));

  // A pair with structure: noise against a blurred, brightened copy.
  Image b = a;
  for (int y0 = 0; y0 < 40; ++y0)
    for (int x0 = 1; x0 < 48; ++x0)
      for (int ch = 0; ch < 3; ++ch)
        b.at(x0, y0)[ch] = 0.5f * (a.at(x0, y0)[ch] + a.at(x0 - 1, y0)[ch]) * 0.9f + 0.08f;
  const std::vector<float> lb = luma_plane(b, Luma::rec709);
  const double expected = direct_ssim(la, lb, 48, 40);
  CHECK(expected < 0.9);  // a real difference, not a trivial case
  CHECK(ssim_map(la, lb, 48, 40).mean() == doctest::Approx(expected).epsilon(1e-9));
  CHECK(compare_images(b, a, {}, 4, Luma::rec709).all.ssim == doctest::Approx(expected).epsilon(1e-9));
  // Too small for one window: no value rather than a made-up one.
  CHECK(std::isnan(ssim_map(std::vector<float>(100, 0), std::vector<float>(100, 0), 10, 10).mean()));
}

TEST_CASE("the distance transform is exact on simple masks") {
  const int w = 37, h = 23;
  std::vector<uint8_t> seeds(w * h, 0);
  CHECK(std::isinf(distance_transform(seeds, w, h)[0]));
  seeds[11 * w + 17] = 1;
  std::vector<float> d = distance_transform(seeds, w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      REQUIRE(d[y * w + x] == doctest::Approx(std::hypot(x - 17, y - 11)).epsilon(1e-6));
  // A pseudo-random mask against brute force over every seed.
  const Image noise = test::noise_image(w, h, 3);
  for (int i = 0; i < w * h; ++i) seeds[i] = noise.data()[i].r > 0.97f;
  d = distance_transform(seeds, w, h);
  double worst = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double best = std::numeric_limits<double>::infinity();
      for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
          if (seeds[j * w + i]) best = std::min(best, std::hypot(x - i, y - j));
      worst = std::max(worst, std::abs(best - d[y * w + x]));
    }
  CHECK(worst < 1e-5);
}

TEST_CASE("boundary pixels: coverage and depth edges, but not a grazing plane's steady depth ramp") {
  const int w = 40, h = 30;
  std::vector<uint8_t> covered(w * h, 1);
  std::vector<float> depth(w * h);
  // A plane: 1/d affine in screen space, steep (d from 1 to 40 across the image).
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) depth[y * w + x] = static_cast<float>(1.0 / (1.0 - 0.024 * x - 0.001 * y));
  std::vector<uint8_t> seeds = boundary_pixels(covered, depth, w, h);
  CHECK(std::count(seeds.begin(), seeds.end(), 1) == 0);
  // An occluder: a nearer square on the plane gives edges on its rim, both sides.
  for (int y = 10; y < 20; ++y)
    for (int x = 10; x < 20; ++x) depth[y * w + x] = 0.5f;
  seeds = boundary_pixels(covered, depth, w, h);
  CHECK(seeds[15 * w + 9] == 1);
  CHECK(seeds[15 * w + 10] == 1);
  CHECK(seeds[15 * w + 19] == 1);
  CHECK(seeds[15 * w + 20] == 1);
  CHECK(seeds[15 * w + 15] == 0);
  CHECK(seeds[15 * w + 30] == 0);
  // Coverage: a hole.
  covered[5 * w + 30] = 0;
  seeds = boundary_pixels(covered, depth, w, h);
  CHECK(seeds[5 * w + 29] == 1);
  CHECK(seeds[5 * w + 30] == 1);
  CHECK(seeds[4 * w + 30] == 1);
  CHECK(seeds[3 * w + 30] == 0);
}

TEST_CASE("regions: the band holds the pixels within d of a boundary, and the scores split accordingly") {
  const int w = 40, h = 30;
  std::vector<uint8_t> seeds(w * h, 0);
  for (int y = 0; y < h; ++y) seeds[y * w + 20] = 1;  // a vertical boundary at x = 20
  const std::vector<float> distance = distance_transform(seeds, w, h);
  Image a = constant(w, h, 0.5f), b = constant(w, h, 0.5f);
  for (int y = 0; y < h; ++y) a.at(21, y) = Rgba{0.7f, 0.7f, 0.7f, 1};  // error only next to it
  const Comparison c = compare_images(a, b, distance, 2, Luma::rec709);
  CHECK(c.has_boundary);
  CHECK(c.boundary.pixels == static_cast<uint64_t>(5 * h));  // x = 18 .. 22
  CHECK(c.interior.pixels == static_cast<uint64_t>((w - 5) * h));
  CHECK(c.interior.mse == 0);
  CHECK(c.boundary.mse == doctest::Approx(0.04 / 5).epsilon(1e-5));
  REQUIRE(c.bins.size() == kDistanceBins + 1);
  CHECK(c.bins[1].pixels == static_cast<uint64_t>(2 * h));
  CHECK(c.bins[1].mse == doctest::Approx(0.02).epsilon(1e-5));
  CHECK(c.bins[2].mse == 0);
}

TEST_SUITE_END();
