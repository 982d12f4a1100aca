/// The affine compositor (splat/gaussians/composite_affine.hpp) against its definition written
/// here in double precision, pixel by pixel (render_gaussians.hpp): fast_exp's error, and the
/// image of a few thousand random Gaussians, as splats and as pixel integrals (`analytic`), where single
/// precision may flip a test at 1/255 or 1e-4 for a rare pixel; the same bytes on 1 and 2 threads and for a
/// window.

#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "splat/gaussians/composite_affine.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

TEST_CASE("fast_exp is exp to 3e-7 relative on [-87, 0]") {
  double worst = 0;
  for (int i = 0; i <= 2'000'000; ++i) {
    const float x = -87.0f * static_cast<float>(i) / 2'000'000;
    const double exact = std::exp(static_cast<double>(x));
    worst = std::max(worst, std::abs(fast_exp(x) - exact) / exact);
  }
  MESSAGE("fast_exp: worst relative error " << worst);
  CHECK(worst < 3e-7);
  CHECK(fast_exp(0.0f) == 1.0f);
  CHECK(fast_exp(-100.0f) == 0.0f);
}

namespace {

// The definition, pixel by pixel in double: front to back over the Gaussians in order, each
// inside its square, alpha = min(0.99, o exp(-e / 2)) skipped below 1/255, the pixel done
// before a transmittance below 1e-4.
// The integral of exp(-u^2 / (2 s^2)) over [u - 1/2, u + 1/2].
double box_integral(double u, double s) {
  const double k = s * std::sqrt(2.0);
  return s * std::sqrt(M_PI / 2) * (std::erf((u + 0.5) / k) - std::erf((u - 0.5) / k));
}

Rgba definition(const std::vector<AffineGaussian>& gs, AffineResponse response, int x, int y,
                const float bg[3], bool& done) {
  double t = 1, c[3] = {0, 0, 0};
  done = false;
  for (const AffineGaussian& g : gs) {
    if (x < g.x0 || x >= g.x1 || y < g.y0 || y >= g.y1) continue;
    const double dx = x + 0.5 - g.mx, dy = y + 0.5 - g.my;
    double alpha;
    if (response == AffineResponse::splat) {
      const double power = -0.5 * (double(g.qa) * dx * dx + double(g.qb) * dx * dy + double(g.qc) * dy * dy);
      alpha = std::min(0.99, power > 0 ? 0.0 : g.opacity * std::exp(power));
    } else {
      alpha = std::min(0.99, g.opacity * box_integral(g.e11 * dx + g.e21 * dy, g.s1) *
                                 box_integral(g.e12 * dx + g.e22 * dy, g.s2));
    }
    if (alpha < 1.0 / 255) continue;
    const double next = t * (1 - alpha);
    if (next < 1e-4) {
      done = true;
      break;
    }
    c[0] += g.r * alpha * t, c[1] += g.g * alpha * t, c[2] += g.b * alpha * t;
    t = next;
  }
  return {static_cast<float>(c[0] + t * bg[0]), static_cast<float>(c[1] + t * bg[1]),
          static_cast<float>(c[2] + t * bg[2]), static_cast<float>(1 - t)};
}

// n random Gaussians of standard deviations 0.4 to 12 px at any angle over a w x h image, 3DGS's
// square about each, in compositing order, for the response.
std::vector<AffineGaussian> random_gaussians(int n, int w, int h, AffineResponse response) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<AffineGaussian> gs;
  for (int i = 0; i < n; ++i) {
    const double s1 = 0.4 + 12 * std::pow(unit(rng), 3), s2 = 0.4 + 12 * std::pow(unit(rng), 3);
    const double angle = 6.283 * unit(rng), c = std::cos(angle), s = std::sin(angle);
    const double v11 = c * c * s1 * s1 + s * s * s2 * s2, v22 = s * s * s1 * s1 + c * c * s2 * s2,
                 v12 = c * s * (s1 * s1 - s2 * s2);
    const double det = v11 * v22 - v12 * v12;
    AffineGaussian g;
    g.mx = -10 + (w + 20) * unit(rng), g.my = -10 + (h + 20) * unit(rng);
    g.qa = static_cast<float>(v22 / det), g.qb = static_cast<float>(-2 * v12 / det),
    g.qc = static_cast<float>(v11 / det);
    g.opacity = static_cast<float>(unit(rng) < 0.6 ? 0.99 : unit(rng));
    g.r = static_cast<float>(unit(rng)), g.g = static_cast<float>(unit(rng)),
    g.b = static_cast<float>(unit(rng));
    g.depth = static_cast<float>(i + 1);
    g.most = affine_reach(g.opacity);
    if (response == AffineResponse::pixel_integral) {  // the axes (c, s) and (-s, c)
      g.e11 = static_cast<float>(c), g.e21 = static_cast<float>(s), g.e12 = static_cast<float>(-s),
      g.e22 = static_cast<float>(c), g.s1 = static_cast<float>(s1), g.s2 = static_cast<float>(s2);
      pixel_integral_bound(g);
    }
    const double mid = 0.5 * (v11 + v22),
                 reach = std::ceil(3 * std::sqrt(mid + std::sqrt(std::max(0.1, mid * mid - det)))) +
                         (response == AffineResponse::pixel_integral ? 0.5 : 0);
    g.x0 = static_cast<int>(std::ceil(g.mx - reach - 0.5)),
    g.x1 = static_cast<int>(std::floor(g.mx + reach - 0.5)) + 1;
    g.y0 = static_cast<int>(std::ceil(g.my - reach - 0.5)),
    g.y1 = static_cast<int>(std::floor(g.my + reach - 0.5)) + 1;
    gs.push_back(g);
  }
  return gs;
}

}  // namespace

TEST_CASE("the affine compositor is its definition up to single precision, on any threads and window") {
  for (const AffineResponse response : {AffineResponse::splat, AffineResponse::pixel_integral}) {
    CAPTURE(static_cast<int>(response));
    constexpr int kW = 150, kH = 110;
    const std::vector<AffineGaussian> gs = random_gaussians(2500, kW, kH, response);
    const float bg[3] = {0.1f, 0.2f, 0.3f};
    const AffineComposite one = composite_affine(gs, response, kW, kH, {}, bg, 1);
    const AffineComposite two = composite_affine(gs, response, kW, kH, {}, bg, 2);
    int off = 0, done = 0;
    double worst = 0;
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        bool spent = false;
        const Rgba a = one.color.at(x, y), b = definition(gs, response, x, y, bg, spent),
                   c2 = two.color.at(x, y);
        CHECK((a.r == c2.r && a.g == c2.g && a.b == c2.b && a.a == c2.a));
        const double d =
            std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b), std::abs(a.a - b.a)});
        worst = std::max(worst, d);
        off += d > 1e-4;
        done += spent;
      }
    MESSAGE("affine compositor: " << off << " of " << kW * kH << " pixels off by more than 1e-4, worst "
                                  << worst << "; " << done << " pixels done");
    // Dense enough that many pixels run out of transmittance (the 1e-4 test), not all.
    CHECK(done > kW * kH / 4);
    CHECK(done < kW * kH * 9 / 10);
    // A flipped test moves a pixel by at most one Gaussian's 1/255 (times the transmittance).
    CHECK(off <= kW * kH / 1000);
    CHECK(worst < 1.0 / 255 + 1e-4);
    // A window's pixels are the whole image's, bytes for bytes, in an image of the window's size.
    const AffineComposite w = composite_affine(gs, response, kW, kH, {37, 21, 101, 90}, bg, 2);
    REQUIRE(w.color.width() == 64);
    REQUIRE(w.color.height() == 69);
    int same = 0;
    for (int y = 21; y < 90; ++y)
      for (int x = 37; x < 101; ++x) {
        const Rgba a = one.color.at(x, y), b = w.color.at(x - 37, y - 21);
        same += a.r == b.r && a.g == b.g && a.b == b.b && a.a == b.a;
      }
    CHECK(same == 64 * 69);
    CHECK(one.pairs > 0);
  }
}
