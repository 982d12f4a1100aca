#include "core/measure/distance.hpp"

#include <algorithm>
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
  std::vector<float> out(static_cast<size_t>(w) * h, std::numeric_limits<float>::infinity());
  bool any = false;
  for (uint8_t s : seeds) any = any || s;
  if (!any) return out;
  const int n = std::max(w, h);
  std::vector<double> f(n), d(n), z(n + 1);
  std::vector<int> v(n);
  // The columns' squared distances are integers, exact in a float below 2^24 (4096 px), so up
  // to that they wait in the output itself (a double grid was 8 bytes a pixel more at the
  // forward render's peak); past it in a grid of doubles. A seedless column's kFar becomes the
  // nearest float, which still loses to any seeded column in the rows' pass.
  std::vector<double> grid;
  const bool in_place = static_cast<double>(h) * h < double(1 << 24);
  if (!in_place) grid.resize(out.size());
  for (int x = 0; x < w; ++x) {
    f.resize(h), d.resize(h);
    for (int y = 0; y < h; ++y) f[y] = seeds[static_cast<size_t>(y) * w + x] ? 0.0 : kFar;
    squared_distance_1d(f, d, v, z);
    for (int y = 0; y < h; ++y) {
      const size_t i = static_cast<size_t>(y) * w + x;
      if (in_place)
        out[i] = static_cast<float>(d[y]);
      else
        grid[i] = d[y];
    }
  }
  for (int y = 0; y < h; ++y) {
    const size_t row = static_cast<size_t>(y) * w;
    f.resize(w);
    for (int x = 0; x < w; ++x) f[x] = in_place ? double(out[row + x]) : grid[row + x];
    d.resize(w);
    squared_distance_1d(f, d, v, z);
    for (int x = 0; x < w; ++x) out[row + x] = static_cast<float>(std::sqrt(d[x]));
  }
  return out;
}

}  // namespace splat
