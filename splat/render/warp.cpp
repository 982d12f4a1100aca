#include "splat/render/warp.hpp"

#include "core/base/error.hpp"
#include "core/base/parallel.hpp"
#include "core/filters/homography_map.hpp"
#include "splat/backward/backward.hpp"
#include "splat/forward/forward_warp.hpp"

namespace splat {

void check_horizon(const Homography& h, int width, int height, const std::string& where) {
  // w is affine on the output, so its sign changes inside the rectangle iff it differs at the
  // corners.
  const Mat3& m = h.matrix();
  int positive = 0;
  for (const Vec2& c : {Vec2(0, 0), Vec2(width, 0), Vec2(0, height), Vec2(width, height)})
    positive += m(2, 0) * c.x() + m(2, 1) * c.y() + m(2, 2) > 0;
  if (positive != 4)
    usage_error(where, "{}; pass --allow-horizon to render {}",
                positive == 0 ? "every output pixel maps behind the viewer (w <= 0 everywhere)"
                              : "the homography's horizon (w = 0) crosses the output",
                positive == 0 ? "it all as border" : "the far side as border");
}

WarpOutput warp_image(const Texture& texture, const Homography& h, const Filter& filter, int width,
                      int height, const WarpSettings& settings) {
  WarpOutput out;
  const int threads = resolve_threads(settings.threads);
  if (!settings.forward) {
    BackwardResult r = render_backward(texture, HomographyMap(h), filter, width, height, threads);
    out.image = std::move(r.image);
    out.stats = r.stats;
    return out;
  }
  SplatOptions so;
  so.normalization = settings.normalization;
  so.threads = threads;
  so.support = settings.splat_support;
  ForwardWarpResult fw = forward_warp(texture, h, filter, width, height, so);
  out.image = std::move(fw.splats.color);
  out.stats.lookups = static_cast<uint64_t>(width) * height;
  out.forward_stats = {
      {"samples", fw.samples},
      {"culled", {{"beyond_horizon", fw.beyond_horizon}, {"out_of_view", fw.splats.out_of_view}}},
      {"kernel_evaluations", fw.splats.kernel_evaluations},
      {"guarded_pixels", fw.splats.guarded}};
  return out;
}

}  // namespace splat
