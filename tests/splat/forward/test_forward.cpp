/// Forward mapping (splatting) through the 2D warp: identity, agreement with backward mapping in
/// the interior, the weight sum, constants, thread independence.

#include <doctest/doctest.h>

#include <cstring>

#include <fmt/format.h>

#include "core/filters/kernels.hpp"
#include "core/measure/metrics.hpp"
#include "core/texture/procedural.hpp"
#include "helpers.hpp"
#include "splat/forward/forward_warp.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

namespace {

ForwardWarpResult forward(const Image& img, const Homography& h, const std::string& spec, int w, int hh,
                          int threads = 2, Normalization n = Normalization::normalize) {
  Texture texture(img, Address::border);
  auto filter = make_filter(spec, "test");
  SplatOptions o;
  o.threads = threads;
  o.normalization = n;
  return forward_warp(texture, h, *filter, w, hh, o);
}

// A mild perspective map (output -> input) and its interior: pixels whose u lies at least
// `margin` texels inside the input.
Homography perspective() {
  Mat3 m;
  m << 1.6, 0.3, 8, -0.1, 1.9, 6, 0.0004, 0.0016, 1;
  return Homography(m);
}

bool interior(const Homography& h, int x, int y, int w, int hh, double margin) {
  const Vec2 u = h.map(Vec2(x + 0.5, y + 0.5)).u;
  return u.x() > margin && u.y() > margin && u.x() < w - margin && u.y() < hh - margin;
}

}  // namespace

TEST_CASE("forward warp by the identity reproduces the input (jsinc) to 1e-4") {
  const Image in = test::noise_image(48, 40);
  const ForwardWarpResult r = forward(in, Homography(), "jsinc", 48, 40);
  double worst = 0;
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 48; ++x)
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, std::abs(double(r.splats.color.at(x, y)[c]) - in.at(x, y)[c]));
  CHECK(worst < 1e-4);
  CHECK(r.samples == 48 * 40);
}

TEST_CASE("forward and backward agree in the interior, and the weight sum is about 1 there") {
  const Image in = make_procedural("zoneplate:size=[320,320]", "test");
  const Homography h = perspective();
  for (const std::string spec : {"jsinc", "ewa"}) {
    CAPTURE(spec);
    const ForwardWarpResult f = forward(in, h, spec, 180, 150);
    const Image b = test::warp(in, h, spec, 180, 150);
    double se = 0;
    size_t n = 0, near_one = 0;
    for (int y = 0; y < 150; ++y)
      for (int x = 0; x < 180; ++x) {
        if (!interior(h, x, y, 320, 320, 16)) continue;
        for (int c = 0; c < 3; ++c) {
          const double d = double(f.splats.color.at(x, y)[c]) - b.at(x, y)[c];
          se += d * d;
        }
        ++n;
        near_one += std::abs(f.splats.weight[static_cast<size_t>(y) * 180 + x] - 1.0f) <= 0.05f;
      }
    REQUIRE(n > 5000);
    const double p = psnr_from_mse(se / (3.0 * n));
    const double share = static_cast<double>(near_one) / n;
    MESSAGE(fmt::format(
        "{}: forward vs backward interior PSNR {:.1f} dB over {} px; weight within 0.05 of 1 on {:.2f}%",
        spec, p, n, 100 * share));
    CHECK(p >= 35.0);
    CHECK(share >= 0.99);
  }
}

TEST_CASE("forward: a constant gives the constant on every pixel with weight, and none shows the weight") {
  const Image in(64, 64, {0.4f, 0.4f, 0.4f, 1.0f});
  const Homography h = perspective();
  const ForwardWarpResult r = forward(in, h, "jsinc", 60, 50);
  size_t weighted = 0;
  for (size_t i = 0; i < r.splats.color.pixel_count(); ++i) {
    if (r.splats.count[i] == 0 || std::abs(r.splats.weight[i]) < 1e-3f) continue;
    ++weighted;
    REQUIRE(r.splats.color.data()[i].r == doctest::Approx(0.4).epsilon(1e-4));
  }
  CHECK(weighted > 500);
  // Unnormalized, the color is 0.4 times the weight: the missing weight shows as darkening.
  const ForwardWarpResult u = forward(in, h, "jsinc", 60, 50, 2, Normalization::none);
  for (size_t i = 0; i < u.splats.color.pixel_count(); i += 7)
    CHECK(u.splats.color.data()[i].r == doctest::Approx(0.4 * u.splats.weight[i]).epsilon(1e-4));
}

TEST_CASE_TEMPLATE_DEFINE("forward output is bitwise identical for 1 and 2 threads", K, forward_threads) {
  const Image in = test::noise_image(96, 96, 3);
  const ForwardWarpResult a = forward(in, perspective(), kernel_spec<K>(), 90, 80, 1);
  const ForwardWarpResult b = forward(in, perspective(), kernel_spec<K>(), 90, 80, 2);
  CHECK(std::memcmp(a.splats.color.data(), b.splats.color.data(),
                    a.splats.color.pixel_count() * sizeof(Rgba)) == 0);
  CHECK(a.splats.weight == b.splats.weight);
  CHECK(*std::max_element(a.splats.weight.begin(), a.splats.weight.end()) > 0.5);  // it splatted
}
TEST_CASE_TEMPLATE_APPLY(forward_threads, SplatKernels);

TEST_SUITE_END();
