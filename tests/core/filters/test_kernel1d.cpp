#include <doctest/doctest.h>

#include "core/filters/kernel1d.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

TEST_CASE("windowed sincs integrate to 1, vanish past the radius and at the integers") {
  for (Window w : {Window::lanczos, Window::hann, Window::kaiser, Window::none}) {
    for (double radius : {2.0, 3.0, 4.5}) {
      CAPTURE(to_string(w));
      CAPTURE(radius);
      WindowedSinc k(radius, w);
      // Midpoint rule on the lookup table: integral 1 to 1e-5.
      const int n = 200000;
      double sum = 0;
      for (int i = 0; i < n; ++i)
        sum += k(static_cast<float>(-radius - 1 + (i + 0.5) * (2 * radius + 2) / n));
      CHECK(sum * (2 * radius + 2) / n == doctest::Approx(1.0).epsilon(1e-5));
      CHECK(k(static_cast<float>(radius)) == 0.0f);
      CHECK(k(static_cast<float>(radius + 0.01)) == 0.0f);
      CHECK(k.exact(radius + 0.5) == 0.0);
      for (int z = 1; z < radius; ++z) {
        CHECK(k(static_cast<float>(z)) == 0.0f);
        CHECK(k(static_cast<float>(-z)) == 0.0f);
      }
      // Lattice sum at the integers is k(0) alone: interpolating up to a constant factor.
      CHECK(k(0.0f) == doctest::Approx(1.0 / k.unnormalized_integral()).epsilon(1e-6));
    }
  }
}

TEST_CASE("the lookup table matches the exact kernel to 1e-6") {
  WindowedSinc k(3, Window::lanczos);
  double worst = 0;
  for (int i = 0; i <= 30000; ++i) {
    const double x = -3.0 + i * 6.0 / 30000;
    worst = std::max(worst, std::abs(k(static_cast<float>(x)) - k.exact(x)));
  }
  CHECK(worst < 1e-6);
}

TEST_CASE("Lanczos-3's frequency response: 0.929 at 0.35 and 0.180 at 0.6 cycles per unit") {
  // These are the numbers the passband bars of the warp stand on (computed independently by
  // numerical Fourier integration of sinc(x) sinc(x/3)).
  WindowedSinc k(3, Window::lanczos);
  auto response = [&](double f) {
    const int n = 60000;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
      const double x = -3 + (i + 0.5) * 6.0 / n;
      sum += k.exact(x) * std::cos(2 * M_PI * f * x);
    }
    return sum * 6.0 / n;
  };
  CHECK(response(0.0) == doctest::Approx(1.0).epsilon(1e-6));
  CHECK(response(0.35) == doctest::Approx(0.9291).epsilon(2e-3));
  CHECK(response(0.6) == doctest::Approx(0.1797).epsilon(2e-3));
}

TEST_CASE("tent, box and Catmull-Rom are partitions of unity") {
  for (double offset : {0.0, 0.13, 0.5, 0.77}) {
    double t = 0, b = 0, c = 0;
    for (int i = -4; i <= 4; ++i) {
      t += tent(static_cast<float>(i + offset));
      b += box(static_cast<float>(i + offset));
      c += catmull_rom(i + offset);
    }
    CHECK(t == doctest::Approx(1.0).epsilon(1e-6));
    CHECK(b == 1.0);
    CHECK(c == doctest::Approx(1.0).epsilon(1e-12));
  }
  CHECK(catmull_rom(0) == 1.0);
  CHECK(catmull_rom(1) == 0.0);
  CHECK(catmull_rom(2) == 0.0);
}

TEST_SUITE_END();
