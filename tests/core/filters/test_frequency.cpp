/// Frequency response measured through the renderer itself, without a reference image
/// (docs/design.md section 7; the bars of the foundation issue). Gain: ideal 1 below 1/2 cycle per
/// output pixel. Residual: ideal 0 above it.

#include <doctest/doctest.h>

#include <fmt/format.h>

#include "core/measure/grating.hpp"
#include "helpers.hpp"
#include "splat/studies/grating_measure.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

TEST_CASE("the grating fit recovers a known synthetic amplitude, mean and RMS") {
  Image img(100, 80);
  const Vec2 f(0.13, -0.07);
  for (int y = 0; y < 80; ++y)
    for (int x = 0; x < 100; ++x) {
      const double phase = 2 * M_PI * (f.x() * (x + 0.5) + f.y() * (y + 0.5)) + 0.4;
      img.at(x, y).r = static_cast<float>(0.4 + 0.27 * std::cos(phase));
    }
  const GratingFit fit = fit_grating(img, f, Tile{0, 0, 100, 80});
  CHECK(fit.amplitude == doctest::Approx(0.27).epsilon(1e-5));
  CHECK(fit.mean == doctest::Approx(0.4).epsilon(1e-3));
  CHECK(fit.rms == doctest::Approx(0.27 / std::sqrt(2.0)).epsilon(1e-2));
  CHECK(passband_gain(fit, 0.54) == doctest::Approx(0.5).epsilon(1e-5));
}

TEST_CASE("jsinc under uniform minification keeps the passband and cuts aliasing") {
  for (double minification : {2.0, 3.3}) {
    for (Vec2 dir : {Vec2(1, 0), Vec2(0, 1)}) {
      CAPTURE(minification);
      CAPTURE(to_string(dir));
      const Mat2 m = Mat2::Identity() * minification;
      const double gain = measure_grating("jsinc", m, 0.35 * dir).gain;
      const double residual06 = measure_grating("jsinc", m, 0.6 * dir).residual;
      const double residual075 = measure_grating("jsinc", m, 0.75 * dir).residual;
      MESSAGE(
          fmt::format("jsinc minification {}: gain(0.35) {:.3f}, residual(0.6) {:.3f}, residual(0.75) {:.3f}",
                      minification, gain, residual06, residual075));
      CHECK(gain >= 0.92);
      CHECK(gain <= 1.02);
      CHECK(residual06 <= 0.20);
      CHECK(residual075 <= 0.10);
    }
  }
}

TEST_CASE("jsinc-aniso under a rotated 4:1 minification: sharp across, clean along") {
  for (double angle : {30.0, 45.0, 110.0}) {
    CAPTURE(angle);
    const Mat2 m = anisotropic_map(4, 1, angle);
    const double a = angle * M_PI / 180;
    const Vec2 along(std::cos(a), std::sin(a)), across(-std::sin(a), std::cos(a));
    const double g25 = measure_grating("jsinc-aniso", m, 0.25 * across).gain;
    const double g35 = measure_grating("jsinc-aniso", m, 0.35 * across).gain;
    const double r60 = measure_grating("jsinc-aniso", m, 0.6 * along).residual;
    const double r75 = measure_grating("jsinc-aniso", m, 0.75 * along).residual;
    MESSAGE(
        fmt::format("jsinc-aniso 4:1 at {} deg: gain(0.25) {:.3f}, gain(0.35) {:.3f}, residual(0.6) {:.3f}, "
                    "residual(0.75) {:.3f}",
                    angle, g25, g35, r60, r75));
    CHECK(g25 >= 0.90);
    CHECK(g35 >= 0.85);
    CHECK(r60 <= 0.30);
    CHECK(r75 <= 0.08);
  }
}

TEST_CASE("the frequency table of the other filters (printed: the paper's 'sinc is sharper' as numbers)") {
  // Not bars: what EWA, tent, trilinear and OIIO keep, so the comparison is a number. Two
  // assertions that hold for any sane implementation keep this test able to fail: the
  // unprefiltered tent aliases badly, and every prefiltering filter passes 0.15 cycles/pixel.
  const Mat2 uniform = Mat2::Identity() * 3.3;
  const Mat2 aniso = anisotropic_map(4, 1, 30);
  const double a = M_PI / 6;
  const Vec2 along(std::cos(a), std::sin(a)), across(-std::sin(a), std::cos(a));
  for (const std::string spec :
       {"jsinc", "jsinc-aniso", "ewa", "tent", "trilinear", "oiio", "oiio:mip=trilinear,interp=bilinear"}) {
    const double g = measure_grating(spec, uniform, Vec2(0.35, 0)).gain;
    const double r = measure_grating(spec, uniform, Vec2(0.6, 0)).residual;
    const double ga = measure_grating(spec, aniso, 0.35 * across).gain;
    const double ra = measure_grating(spec, aniso, 0.75 * along).residual;
    const double g15 = measure_grating(spec, uniform, Vec2(0.15, 0)).gain;
    MESSAGE(
        fmt::format("{:<12} uniform 3.3: gain(0.35) {:.3f} residual(0.6) {:.3f} | 4:1 at 30 deg: "
                    "gain across(0.35) {:.3f} residual along(0.75) {:.3f}",
                    spec, g, r, ga, ra));
    if (spec == "tent") CHECK(r > 0.5);
    if (spec != "tent") CHECK(g15 > 0.6);
  }
}

TEST_SUITE_END();
