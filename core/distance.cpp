#include "core/distance.hpp"

#include <cmath>
#include <cstddef>
#include <limits>

namespace splat {

namespace {

constexpr double kFar = 1e20;  // "no seed": large but finite, so the parabola arithmetic stays exact

// The squared distance transform of one sampled function f along a line (the paper's DT(f)).
void squared_distance_1d(const std::vector<double>& f, std::vector<double>& d, std::vector<int>& v,
                         std::vector<double>& z) {
  const int n = static_cast<int>(f.size());
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    // Where the parabola from q meets the rightmost one of the envelope.
    double s = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * q - 2.0 * v[k]);
    while (s <= z[k]) {
      --k;
      s = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * q - 2.0 * v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    d[q] = double(q - v[k]) * (q - v[k]) + f[v[k]];
  }
}

}  // namespace

std::vector<float> distance_transform(const std::vector<uint8_t>& seeds, int w, int h) {
  std::vector<double> grid(static_cast<size_t>(w) * h);
  bool any = false;
  for (size_t i = 0; i < grid.size(); ++i) {
    grid[i] = seeds[i] ? 0.0 : kFar;
    any = any || seeds[i];
  }
  std::vector<float> out(grid.size(), std::numeric_limits<float>::infinity());
  if (!any) return out;
  const int n = std::max(w, h);
  std::vector<double> f(n), d(n), z(n + 1);
  std::vector<int> v(n);
  for (int x = 0; x < w; ++x) {
    f.resize(h), d.resize(h);
    for (int y = 0; y < h; ++y) f[y] = grid[static_cast<size_t>(y) * w + x];
    squared_distance_1d(f, d, v, z);
    for (int y = 0; y < h; ++y) grid[static_cast<size_t>(y) * w + x] = d[y];
  }
  for (int y = 0; y < h; ++y) {
    f.assign(grid.begin() + static_cast<std::ptrdiff_t>(y) * w,
             grid.begin() + static_cast<std::ptrdiff_t>(y + 1) * w);
    d.resize(w);
    squared_distance_1d(f, d, v, z);
    for (int x = 0; x < w; ++x) out[static_cast<size_t>(y) * w + x] = static_cast<float>(std::sqrt(d[x]));
  }
  return out;
}

}  // namespace splat
