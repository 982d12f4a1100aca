#include "splatter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "filters/kernel_ewa.hpp"
#include "filters/kernel_filter.hpp"
#include "filters/kernel_jsinc.hpp"
#include "filters/kernel_jsinc_aniso.hpp"
#include "filters/kernel_tent_box.hpp"
#include "parallel.hpp"

namespace splat {

namespace {

constexpr int kTile = 32;

struct Accumulator {
  float wc[4] = {0, 0, 0, 0};
  float w = 0;
  float wn[3] = {0, 0, 0};
  uint32_t count = 0;
  float z = std::numeric_limits<float>::infinity();  ///< fuzzy: depth of the surface kept
};

struct Box {
  int x0, y0, x1, y1;  ///< pixels [x0, x1) x [y0, y1)
};

// Screen bounding box of the support: the texture-space box |ds| <= hs, |dt| <= ht mapped by
// A = J^-1, around x_k.
template <class K>
Box support_box(const K& kernel, const typename K::Footprint& fp, const Splat& s, const Mat2& a) {
  const Vec2 h = kernel.half_extent(fp);
  const double ex = std::abs(a(0, 0)) * h.x() + std::abs(a(0, 1)) * h.y();
  const double ey = std::abs(a(1, 0)) * h.x() + std::abs(a(1, 1)) * h.y();
  auto lo = [](double v) { return static_cast<int>(std::max(-1e9, std::ceil(v - 0.5))); };
  auto hi = [](double v) { return static_cast<int>(std::min(1e9, std::floor(v - 0.5))) + 1; };
  return {lo(s.x - ex), lo(s.y - ey), hi(s.x + ex), hi(s.y + ey)};
}

template <class K>
void splat_tile(const K& kernel, const std::vector<Splat>& splats, const std::vector<uint32_t>& list,
                const std::vector<DepthPlane>& planes, const std::vector<float>& visible_depth, int width,
                const Tile& tile, const SplatOptions& o, std::vector<Accumulator>& acc,
                uint64_t& evaluations) {
  const int tw = tile.width();
  for (uint32_t index : list) {
    const Splat& s = splats[index];
    Mat2 j;
    j << s.j11, s.j12, s.j21, s.j22;
    const auto fp = kernel.footprint(j);
    const Box b = support_box(kernel, fp, s, j.inverse());
    const int x0 = std::max(b.x0, tile.x0), x1 = std::min(b.x1, tile.x1);
    const int y0 = std::max(b.y0, tile.y0), y1 = std::min(b.y1, tile.y1);
    for (int py = y0; py < y1; ++py) {
      const float dy = py + 0.5f - s.y;
      for (int px = x0; px < x1; ++px) {
        const float dx = px + 0.5f - s.x;
        // du = J (x - x_k)
        const float ds = s.j11 * dx + s.j12 * dy, dt = s.j21 * dx + s.j22 * dy;
        const float w = kernel.weight(fp, ds, dt);
        ++evaluations;
        if (w == 0.0f) continue;
        Accumulator& a = acc[static_cast<size_t>(py - tile.y0) * tw + (px - tile.x0)];
        if (o.visibility != Visibility::none && s.face >= 0) {
          const DepthPlane& p = planes[s.face];
          const float inv = p.a * (px + 0.5f) + p.b * (py + 0.5f) + p.c;
          const float d = inv > 0 ? 1.0f / inv : std::numeric_limits<float>::infinity();
          const float tol = static_cast<float>(o.depth_tolerance);
          if (o.visibility == Visibility::mesh_depth) {
            const float visible = visible_depth[static_cast<size_t>(py) * width + px];
            if (std::isfinite(visible) && std::abs(d - visible) > tol * visible) continue;
          } else {  // fuzzy: an epsilon z-buffer (Zwicker et al. 2001), in this tile's fixed order
            if (d < a.z * (1 - tol)) {
              a = Accumulator{};
              a.z = d;
            } else if (d > a.z * (1 + tol)) {
              continue;
            }
            a.z = std::min(a.z, d);
          }
        }
        for (int c = 0; c < 4; ++c) a.wc[c] += w * s.color[c];
        a.w += w;
        a.wn[0] += w * s.nx, a.wn[1] += w * s.ny, a.wn[2] += w * s.nz;
        ++a.count;
      }
    }
  }
}

// The one list of splattable kernels: calls visit(kernel_filter) with the concrete
// KernelFilter<K> and returns true, or returns false if `f` is none of them.
template <class F>
bool visit_kernel_filter(const Filter& f, F&& visit) {
  if (auto* k = dynamic_cast<const KernelFilter<JsincKernel>*>(&f)) return visit(*k), true;
  if (auto* k = dynamic_cast<const KernelFilter<JsincAnisoKernel>*>(&f)) return visit(*k), true;
  if (auto* k = dynamic_cast<const KernelFilter<EwaKernel>*>(&f)) return visit(*k), true;
  if (auto* k = dynamic_cast<const KernelFilter<TentKernel>*>(&f)) return visit(*k), true;
  if (auto* k = dynamic_cast<const KernelFilter<BoxKernel>*>(&f)) return visit(*k), true;
  return false;
}

// Calls run(kernel) with the concrete kernel, so the splatting loops are templates over it.
template <class F>
void with_kernel(const Filter& f, F&& run) {
  if (!visit_kernel_filter(f, [&](const auto& kf) { run(kf.kernel()); }))
    throw std::logic_error("not a splattable filter: " + f.to_string());
}

}  // namespace

bool is_splattable(const Filter& f) {
  return visit_kernel_filter(f, [](const auto&) {});
}

double splat_max_footprint(const Filter& f) {
  double m = 0;
  if (!visit_kernel_filter(f, [&](const auto& kf) { m = kf.max_footprint(); }))
    throw std::logic_error("not a splattable filter: " + f.to_string());
  return m > 0 && m < 1e29 ? m : 1e29;  // tent and box have no budget (1e30)
}

SplatResult splat_all(const Filter& filter, const std::vector<Splat>& splats,
                      const std::vector<DepthPlane>& planes, const std::vector<float>& visible_depth,
                      int width, int height, const Rgba& background, const SplatOptions& o) {
  SplatResult r;
  const std::vector<Tile> tiles = make_tiles(width, height, kTile);
  const int tiles_x = (width + kTile - 1) / kTile, tiles_y = (height + kTile - 1) / kTile;
  std::vector<std::vector<uint32_t>> bins(tiles.size());
  with_kernel(filter, [&](const auto& kernel) {
    // Binning, serial and in splat order: each tile's list is in global order.
    for (uint32_t i = 0; i < splats.size(); ++i) {
      const Splat& s = splats[i];
      Mat2 j;
      j << s.j11, s.j12, s.j21, s.j22;
      const Box b = support_box(kernel, kernel.footprint(j), s, j.inverse());
      const int x0 = std::max(b.x0, 0), x1 = std::min(b.x1, width), y0 = std::max(b.y0, 0),
                y1 = std::min(b.y1, height);
      if (x1 <= x0 || y1 <= y0) {
        ++r.out_of_view;
        continue;
      }
      for (int ty = y0 / kTile; ty <= (y1 - 1) / kTile && ty < tiles_y; ++ty)
        for (int tx = x0 / kTile; tx <= (x1 - 1) / kTile && tx < tiles_x; ++tx)
          bins[ty * tiles_x + tx].push_back(i);
    }
    r.color = Image(width, height, Image::Uninitialized{});
    r.weight.assign(static_cast<size_t>(width) * height, 0.0f);
    r.count.assign(r.weight.size(), 0);
    r.normal.assign(r.weight.size(), Vec3::Zero());
    r.guarded_mask.assign(r.weight.size(), 0);
    std::vector<uint64_t> evaluations(tiles.size(), 0), guarded(tiles.size(), 0);
    parallel_for_tiles(tiles.size(), o.threads, [&](size_t t) {
      const Tile& tile = tiles[t];
      std::vector<Accumulator> acc(static_cast<size_t>(tile.width()) * tile.height());
      splat_tile(kernel, splats, bins[t], planes, visible_depth, width, tile, o, acc, evaluations[t]);
      for (int y = tile.y0; y < tile.y1; ++y)
        for (int x = tile.x0; x < tile.x1; ++x) {
          const Accumulator& a = acc[static_cast<size_t>(y - tile.y0) * tile.width() + (x - tile.x0)];
          const size_t i = static_cast<size_t>(y) * width + x;
          r.weight[i] = a.w;
          r.count[i] = a.count;
          const Vec3 n(a.wn[0], a.wn[1], a.wn[2]);
          r.normal[i] = n.norm() > 0 ? Vec3(n.normalized()) : Vec3::Zero();
          Rgba c = background;
          c.a = 0;
          if (a.count > 0) {
            const bool divide = std::abs(a.w) >= o.min_weight;
            if (!divide) ++guarded[t], r.guarded_mask[i] = 1;
            Rgba normalized{};
            if (divide) normalized = {a.wc[0] / a.w, a.wc[1] / a.w, a.wc[2] / a.w, 1.0f};
            switch (o.normalization) {
              case Normalization::normalize:
                if (divide) c = normalized;
                break;
              case Normalization::none:
                c = {a.wc[0], a.wc[1], a.wc[2], std::clamp(a.w, 0.0f, 1.0f)};
                break;
              case Normalization::alpha: {
                const float alpha = std::clamp(a.w, 0.0f, 1.0f);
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
    for (size_t t = 0; t < tiles.size(); ++t) r.kernel_evaluations += evaluations[t], r.guarded += guarded[t];
  });
  return r;
}

}  // namespace splat
