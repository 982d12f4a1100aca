#pragma once
/// A `Filter` made of one texture-space kernel (jsinc, jsinc-aniso, ewa, tent, box): for each
/// pixel, the footprint from J, a pyramid level if the footprint passes `max_footprint` texels
/// per axis (as pbrt and OIIO bound their cost), then the gather at that level.

#include <cmath>
#include <string>
#include <utility>

#include "core/filters/filter.hpp"
#include "core/filters/gather.hpp"

namespace splat {

template <class K>
class KernelFilter : public Filter {
 public:
  KernelFilter(std::string description, K kernel, double max_footprint)
      : m_description(std::move(description)), m_kernel(std::move(kernel)), m_max_footprint(max_footprint) {}

  std::string to_string() const override { return m_description; }
  const K& kernel() const { return m_kernel; }
  double max_footprint() const { return m_max_footprint; }

  void render(const Texture& texture, const ScreenMap& map, const Tile& tile, TileOutput out,
              FilterStats& stats) const override {
    std::vector<TexelQuery> queries(tile.width());
    GatherScratch scratch;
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
        out.at(x, y) = filter_one(texture, q.u, q.jacobian, scratch, stats);
      }
    }
  }

  Rgba filter_one(const Texture& texture, const Vec2& u, const Mat2& jacobian, GatherScratch& scratch,
                  FilterStats& stats) const {
    auto fp = m_kernel.footprint(jacobian);
    const double extent = m_kernel.extent(fp);
    if (extent > m_max_footprint && texture.level_count() > 1) {
      // The coarsest level L with extent / 2^L <= max_footprint.
      const int level_index = std::min(static_cast<int>(std::ceil(std::log2(extent / m_max_footprint))),
                                       texture.level_count() - 1);
      const TextureLevel& level = texture.level(level_index);
      Mat2 j = jacobian;
      j.row(0) /= level.scale_s;
      j.row(1) /= level.scale_t;
      ++stats.footprint_caps;
      return gather(m_kernel, m_kernel.footprint(j), level, texture.address(), u.x() / level.scale_s,
                    u.y() / level.scale_t, scratch, stats.texels);
    }
    return gather(m_kernel, fp, texture.level(0), texture.address(), u.x(), u.y(), scratch, stats.texels);
  }

 private:
  std::string m_description;
  K m_kernel;
  double m_max_footprint;
};

}  // namespace splat
