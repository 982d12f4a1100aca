#include "core/filters/kernel_jinc.hpp"

#include <cmath>
#include <map>
#include <mutex>
#include <tuple>

#include <fmt/format.h>

#include "core/filters/kernel_filter.hpp"
#include "core/filters/sinc_tables.hpp"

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

namespace {

// jinc's radial profiles, shared as the sinc tables are (sinc_tables.hpp).
std::shared_ptr<const KernelTable> shared_jinc_table(double radius, double cutoff, Window window, double beta,
                                                     const std::string& where) {
  static std::mutex mutex;
  static std::map<std::tuple<double, double, int, double>, std::shared_ptr<const KernelTable>> tables;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& table = tables[{radius, cutoff, static_cast<int>(window), window == Window::kaiser ? beta : 0.0}];
  if (!table)
    table =
        std::make_shared<const KernelTable>(jinc_profile(radius, cutoff, window, beta), radius, true, where);
  return table;
}

}  // namespace

FilterEntry jinc_entry() {
  return {
      JincKernel::name,
      "the radial 2D low-pass (jinc) in the footprint's principal frame; interpolating Lanczos-3 at unit "
      "scale",
      {{"radius", 6.0, "support of the profile in texels at footprint 1 (|x| < radius)"},
       {"window", "lanczos", "window of the jinc: lanczos (the jinc's own), hann, kaiser, none"},
       {"beta", 6.0, "Kaiser window shape (window=kaiser only)"},
       {"cutoff_scale", 1.1, "the pass band's disc, in units of 1/2 cycle per pixel: jinc(cutoff_scale r)"},
       {"hand_over", 1.5,
        "footprint scale from which the jinc alone filters (Lanczos-3 at 1 and below, a blend between)"},
       max_footprint_param()},
      [](const Params& p) -> std::unique_ptr<Filter> {
        const double radius = p.number_in("radius", 1, 16), cutoff = p.number_in("cutoff_scale", 0.25, 4);
        const double beta = p.number_in("beta", 0, 40), hand_over = p.number_in("hand_over", 1.01, 16);
        const Window window =
            parse_window(p.choice("window", {"lanczos", "hann", "kaiser", "none"}), p.where());
        JincKernel k{shared_jinc_table(radius, cutoff, window, beta, p.where()), shared_lanczos3(),
                     hand_over};
        const std::string d =
            fmt::format("{}:radius={},window={},cutoff_scale={},hand_over={},max_footprint={}",
                        JincKernel::name, radius, p.text("window"), cutoff, hand_over, max_footprint_of(p));
        return std::make_unique<KernelFilter<JincKernel>>(d, k, max_footprint_of(p));
      }};
}

}  // namespace splat
