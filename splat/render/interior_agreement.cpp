#include "splat/render/interior_agreement.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/measure/metrics.hpp"
#include "splat/scene/scene_boundary.hpp"

namespace splat {

InteriorAgreement interior_agreement(const SceneRender& forward, const SceneRender& backward,
                                     double band_px) {
  const int w = backward.color.width(), h = backward.color.height();
  if (forward.color.width() != w || forward.color.height() != h ||
      forward.weight.size() != backward.depth.size())
    throw std::invalid_argument("interior_agreement: a forward and a backward render of one view");
  const std::vector<float> edge = depth_boundary_distance(backward.depth, w, h);
  InteriorAgreement a;
  double squared = 0;
  uint64_t near_one = 0;
  for (size_t i = 0; i < edge.size(); ++i) {
    if (!std::isfinite(backward.depth[i]) || !(edge[i] > band_px)) continue;
    ++a.pixels;
    near_one += std::abs(forward.weight[i] - 1.0f) <= 0.05f;
    const Rgba f = forward.color.data()[i], b = backward.color.data()[i];
    for (int c = 0; c < 3; ++c) {
      const double d = double(f[c]) - b[c];
      squared += d * d;
      a.max_error = std::max(a.max_error, std::abs(d));
    }
  }
  if (a.pixels > 0) {
    a.psnr = psnr_from_mse(squared / (3.0 * a.pixels));
    a.weight_near_one = double(near_one) / a.pixels;
  }
  return a;
}

}  // namespace splat
