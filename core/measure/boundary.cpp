#include "core/measure/boundary.hpp"

#include <algorithm>
#include <cmath>

namespace splat {

std::vector<uint8_t> boundary_pixels(const std::vector<uint8_t>& covered, const std::vector<float>& depth,
                                     int w, int h) {
  std::vector<uint8_t> seeds(static_cast<size_t>(w) * h, 0);
  auto idx = [w](int x, int y) { return static_cast<size_t>(y) * w + x; };
  auto inv = [&](int x, int y) { return 1.0 / static_cast<double>(depth[idx(x, y)]); };
  auto has = [&](int x, int y) { return x >= 0 && y >= 0 && x < w && y < h && covered[idx(x, y)]; };
  // The pair p = (x, y), q = p + (dx, dy).
  auto test = [&](int x, int y, int dx, int dy) {
    const int qx = x + dx, qy = y + dy;
    if (qx >= w || qy >= h) return;
    const bool cp = covered[idx(x, y)], cq = covered[idx(qx, qy)];
    bool edge = cp != cq;
    if (cp && cq) {
      const double a = inv(x, y), b = inv(qx, qy), jump = std::abs(b - a);
      double step = 0;
      if (has(x - dx, y - dy)) step = std::max(step, std::abs(a - inv(x - dx, y - dy)));
      if (has(qx + dx, qy + dy)) step = std::max(step, std::abs(inv(qx + dx, qy + dy) - b));
      edge = jump > kDepthEdgeRatio * step + 1e-3 * std::max(a, b);
    }
    if (edge) seeds[idx(x, y)] = seeds[idx(qx, qy)] = 1;
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      test(x, y, 1, 0);
      test(x, y, 0, 1);
    }
  return seeds;
}

}  // namespace splat
