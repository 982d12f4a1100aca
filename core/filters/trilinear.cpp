#include "core/filters/trilinear.hpp"

#include <algorithm>
#include <cmath>

#include "core/filters/gather.hpp"
#include "core/filters/kernel_tent_box.hpp"

namespace splat {

double TrilinearFilter::level_of_detail(const Mat2& j) {
  const double longer = std::max(j.col(0).norm(), j.col(1).norm());
  return std::log2(std::max(longer, 1e-30));
}

void TrilinearFilter::render(const Texture& texture, const ScreenMap& map, const Tile& tile, TileOutput out,
                             FilterStats& stats) const {
  const TentKernel tent;
  GatherScratch scratch;
  std::vector<TexelQuery> queries(tile.width());
  const int last = texture.level_count() - 1;
  auto bilinear = [&](int l, const Vec2& u) {
    const TextureLevel& level = texture.level(l);
    return gather(tent, {}, level, texture.address(), u.x() / level.scale_s, u.y() / level.scale_t, scratch,
                  stats.texels);
  };
  for (int y = tile.y0; y < tile.y1; ++y) {
    map.map_span(y, tile.x0, tile.x1, queries.data());
    for (int x = tile.x0; x < tile.x1; ++x) {
      const TexelQuery& q = queries[x - tile.x0];
      ++stats.lookups;
      if (!q.valid) {
        out.at(x, y) = {};
        ++stats.invalid;
        continue;
      }
      const double lambda = std::clamp(level_of_detail(q.jacobian), 0.0, static_cast<double>(last));
      const int l0 = static_cast<int>(std::floor(lambda));
      const float f = static_cast<float>(lambda - l0);
      Rgba c = bilinear(l0, q.u);
      if (f > 0 && l0 < last) c = c * (1 - f) + bilinear(l0 + 1, q.u) * f;
      out.at(x, y) = c;
    }
  }
}

FilterEntry trilinear_entry() {
  return {"trilinear",
          "OpenGL MIP-map: bilinear in the two nearest levels, linear between (backward only)",
          {},
          [](const Params&) -> std::unique_ptr<Filter> { return std::make_unique<TrilinearFilter>(); }};
}

}  // namespace splat
