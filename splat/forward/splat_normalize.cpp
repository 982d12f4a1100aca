// The splatter's last step (docs/design.md section 5, step 5): the sums back into pixels, each
// divided per the normalization policy, and the counts of the tiles summed.

#include <cmath>

#include <tbb/parallel_for.h>

#include "core/base/parallel.hpp"
#include "splat/forward/splatter_impl.hpp"

namespace splat {

using namespace splatting;

SplatResult Splatter::Impl::finish(const Rgba& background) {
  const int width = frame.width(), height = frame.height();  // the planes' (the frame's)
  std::vector<uint64_t> guarded(height, 0);
  assign_touched(r.guarded_mask, static_cast<size_t>(width) * height, uint8_t{0}, o.threads);
  in_arena(o.threads, [&] {
    tbb::parallel_for(0, height, [&](int y) {
      // The sums' rows back into pixels (Sums: blocked while the splats came in).
      thread_local std::vector<float> scratch;
      scratch.resize(4 * static_cast<size_t>(width));
      unblock_row(reinterpret_cast<float*>(r.color.row(y)), width, 4, scratch.data());
      if (o.sum_normal)
        unblock_row(r.normal[static_cast<size_t>(y) * width].data(), width, 3, scratch.data());
      for (int x = 0; x < width; ++x) {
        const size_t i = static_cast<size_t>(y) * width + x;
        const Rgba wc = r.color.at(x, y);
        const float w = r.weight[i];
        if (o.sum_normal) {
          Vec3f& n = r.normal[i];
          n = n.norm() > 0 ? Vec3f(n.normalized()) : Vec3f::Zero();
        }
        if (o.sum_depth)
          r.depth[i] = w > 0 && r.depth[i] > 0 ? r.depth[i] / w : std::numeric_limits<float>::infinity();
        Rgba c = background;
        c.a = 0;
        if (r.landed[i]) {
          const bool divide = std::abs(w) >= o.min_weight;
          if (!divide) ++guarded[y], r.guarded_mask[i] = 1;
          Rgba normalized{};
          if (divide) normalized = {wc.r / w, wc.g / w, wc.b / w, 1.0f};
          switch (o.normalization) {
            case Normalization::normalize:
              if (divide) c = normalized;
              break;
            case Normalization::none:
              c = {wc.r, wc.g, wc.b, std::clamp(w, 0.0f, 1.0f)};
              break;
            case Normalization::alpha: {
              const float alpha = std::clamp(w, 0.0f, 1.0f);
              if (divide)
                c = {alpha * normalized.r + (1 - alpha) * background.r,
                     alpha * normalized.g + (1 - alpha) * background.g,
                     alpha * normalized.b + (1 - alpha) * background.b, alpha};
              break;
            }
          }
        }
        r.color.at(x, y) = c;
      }
    });
  });
  for (uint64_t g : guarded) r.guarded += g;
  for (const TileCounts& c : counts)
    r.kernel_evaluations += c.evaluations, r.clipped += c.clipped, r.out_of_view += c.out_of_view,
        r.cut_to_face += c.cut_to_face;
  return std::move(r);
}

}  // namespace splat
