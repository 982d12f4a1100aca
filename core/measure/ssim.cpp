#include "core/measure/ssim.hpp"

#include <array>
#include <cmath>
#include <limits>

#include <tbb/parallel_for.h>

namespace splat {

namespace {

std::array<double, 2 * SsimMap::kRadius + 1> gaussian_window() {
  std::array<double, 2 * SsimMap::kRadius + 1> g{};
  double sum = 0;
  for (int k = -SsimMap::kRadius; k <= SsimMap::kRadius; ++k)
    sum += g[k + SsimMap::kRadius] = std::exp(-(k * k) / (2 * 1.5 * 1.5));
  for (double& v : g) v /= sum;  // the 2D window is the outer product, so it sums to 1 as well
  return g;
}

}  // namespace

double SsimMap::mean() const {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

SsimMap ssim_map(const std::vector<float>& x, const std::vector<float>& y, int w, int h, double data_range) {
  constexpr int r = SsimMap::kRadius;
  SsimMap map;
  if (w <= 2 * r || h <= 2 * r) return map;
  map.width = w - 2 * r;
  map.height = h - 2 * r;
  map.values.resize(static_cast<size_t>(map.width) * map.height);
  const auto g = gaussian_window();
  const double c1 = (0.01 * data_range) * (0.01 * data_range), c2 = (0.03 * data_range) * (0.03 * data_range);

  // The window is separable: filter rows first (valid in x), then columns (valid in y), for the
  // five moments x, y, x^2, y^2, xy.
  const int mw = map.width;
  std::vector<std::array<double, 5>> rows(static_cast<size_t>(mw) * h);
  tbb::parallel_for(0, h, [&](int j) {
    for (int i = 0; i < mw; ++i) {
      std::array<double, 5> m{};
      for (int k = 0; k <= 2 * r; ++k) {
        const size_t p = static_cast<size_t>(j) * w + i + k;
        const double a = x[p], b = y[p];
        m[0] += g[k] * a, m[1] += g[k] * b, m[2] += g[k] * a * a, m[3] += g[k] * b * b, m[4] += g[k] * a * b;
      }
      rows[static_cast<size_t>(j) * mw + i] = m;
    }
  });
  tbb::parallel_for(0, map.height, [&](int j) {
    for (int i = 0; i < mw; ++i) {
      std::array<double, 5> m{};
      for (int k = 0; k <= 2 * r; ++k) {
        const auto& v = rows[static_cast<size_t>(j + k) * mw + i];
        for (int c = 0; c < 5; ++c) m[c] += g[k] * v[c];
      }
      const double mu_x = m[0], mu_y = m[1];
      const double var_x = m[2] - mu_x * mu_x, var_y = m[3] - mu_y * mu_y, cov = m[4] - mu_x * mu_y;
      map.values[static_cast<size_t>(j) * mw + i] = ((2 * mu_x * mu_y + c1) * (2 * cov + c2)) /
                                                    ((mu_x * mu_x + mu_y * mu_y + c1) * (var_x + var_y + c2));
    }
  });
  return map;
}

}  // namespace splat
