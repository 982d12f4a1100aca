#include "core/filters/kernel_jinc.hpp"

#include <cmath>

namespace splat {

double jinc(double x) {
  const double px = M_PI * std::abs(x);
  if (px < 1e-8) return 1.0;
  return 2 * std::cyl_bessel_j(1.0, px) / px;
}

std::vector<double> jinc_profile(double radius, double cutoff_scale, Window window, double kaiser_beta) {
  // The first zero of J1(pi x), at x = 3.8317 / pi: jinc(kFirstZero r / R) is 0 at r = R.
  constexpr double kFirstZero = 1.2196698912665045;
  const int n = static_cast<int>(std::ceil(1024 * radius)) + 1;
  std::vector<double> samples(n);
  for (int i = 0; i < n; ++i) {
    const double r = radius * i / (n - 1), x = r / radius;
    double w = 1;
    switch (window) {
      case Window::lanczos:
        w = jinc(kFirstZero * x);
        break;
      case Window::hann:
        w = 0.5 + 0.5 * std::cos(M_PI * x);
        break;
      case Window::kaiser:
        w = std::cyl_bessel_i(0.0, kaiser_beta * std::sqrt(std::max(0.0, 1 - x * x))) /
            std::cyl_bessel_i(0.0, kaiser_beta);
        break;
      case Window::none:
        break;
    }
    samples[i] = jinc(cutoff_scale * r) * w;
  }
  return samples;
}

}  // namespace splat
