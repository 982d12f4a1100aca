#include "splatter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "filters/kernel_ewa.hpp"
#include "filters/kernel_filter.hpp"
#include "filters/kernel_jsinc.hpp"
#include "filters/kernel_jsinc_aniso.hpp"
#include "filters/kernel_tent_box.hpp"
#include "footprint.hpp"
#include "parallel.hpp"

namespace splat {

namespace {

constexpr int kTile = 32;

struct Accumulator {
  float wc[4] = {0, 0, 0, 0};
  float w = 0;
  float wn[3] = {0, 0, 0};
  float wd = 0;  ///< sum w d
  uint32_t count = 0;
  float z = std::numeric_limits<float>::infinity();  ///< fuzzy: depth of the surface kept
};

struct Box {
  int x0, y0, x1, y1;  ///< pixels [x0, x1) x [y0, y1)
};

// What a splat needs in every tile it reaches, computed once.
template <class K>
struct Prepared {
  typename K::Footprint fp;
  Box box;
  bool exact = false;         ///< u(x) - u_k = (rs . x, rt . x) / (rw . x), else J (x - x_k)
  bool depth = false;         ///< rw . x is the inverse depth
  float rs[3], rt[3], rw[3];  ///< the face map in the sample's level, about x_k, minus u_k
  bool clip = false;          ///< the support is cut to |du . e2| <= h2
  float e2x = 0, e2y = 1;     ///< minor singular direction of J, texture space
  float h2 = 0;               ///< half width kept across the major axis, texels
  float scale = 1;            ///< 1 / the clipped support's mass
};

// The texture offset du = u(x) - u_k of pixel center (xc, yc), its inverse depth (0 if none),
// or false where the pixel's ray misses the face's plane in front of the camera.
template <class K>
inline bool offset_at(const Prepared<K>& p, const Splat& s, float xc, float yc, float& ds, float& dt,
                      float& inverse_depth) {
  if (!p.exact) {
    const float dx = xc - s.x, dy = yc - s.y;
    ds = s.j11 * dx + s.j12 * dy, dt = s.j21 * dx + s.j22 * dy;
    inverse_depth = 0;
    return true;
  }
  const float dx = xc - s.x, dy = yc - s.y;
  const float w = p.rw[0] * dx + p.rw[1] * dy + p.rw[2];
  if (!(w > 0)) return false;
  const float iw = 1 / w;
  ds = (p.rs[0] * dx + p.rs[1] * dy + p.rs[2]) * iw;
  dt = (p.rt[0] * dx + p.rt[1] * dy + p.rt[2]) * iw;
  inverse_depth = p.depth ? w : 0;
  return true;
}

template <class K>
inline bool inside_clip(const Prepared<K>& p, float ds, float dt) {
  return !p.clip || std::abs(ds * p.e2x + dt * p.e2y) <= p.h2;
}

// A convex polygon of at most 8 corners: a box cut by two lines has at most 6.
struct Polygon {
  Vec2 v[8];
  int n = 0;
  void push(const Vec2& p) { v[n++] = p; }
};

template <class K>
Prepared<K> prepare(const K& kernel, const Splat& s, const std::vector<FaceMap>& maps, SplatSupport support) {
  Prepared<K> p;
  Mat2 j;
  j << s.j11, s.j12, s.j21, s.j22;
  p.fp = kernel.footprint(j);
  const Vec2 h = kernel.half_extent(p.fp);
  // The texture-space support around u_k: the kernel's box, for jsinc perhaps cut below.
  Polygon poly;
  poly.push({-h.x(), -h.y()}), poly.push({h.x(), -h.y()}), poly.push({h.x(), h.y()}),
      poly.push({-h.x(), h.y()});
  if constexpr (std::is_same_v<K, JsincKernel>) {
    if (support == SplatSupport::footprint) {
      const PrincipalFootprint pf = principal_footprint(j);
      // Across the major axis, keep the footprint's own aspect: the box's reach along e1 times
      // max(s2, 1) / max(s1, 1). An isotropic or axis-aligned footprint is left whole.
      const double reach1 = std::abs(h.x() * pf.e1.x()) + std::abs(h.y() * pf.e1.y());
      const double reach2 = std::abs(h.x() * pf.e2.x()) + std::abs(h.y() * pf.e2.y());
      const double h2 = std::sqrt(2.0) * reach1 * std::max(pf.s2, 1.0) / std::max(pf.s1, 1.0);
      if (reach2 > h2 * (1 + 1e-6)) {
        p.clip = true;
        p.e2x = static_cast<float>(pf.e2.x()), p.e2y = static_cast<float>(pf.e2.y());
        p.h2 = static_cast<float>(h2);
        for (double side : {1.0, -1.0}) {  // Sutherland-Hodgman against side (du . e2) <= h2
          Polygon cut;
          for (int i = 0; i < poly.n; ++i) {
            const Vec2 &u0 = poly.v[i], &u1 = poly.v[(i + 1) % poly.n];
            const double f0 = h2 - side * u0.dot(pf.e2), f1 = h2 - side * u1.dot(pf.e2);
            if (f0 >= 0) cut.push(u0);
            if ((f0 >= 0) != (f1 >= 0)) cut.push(u0 + (u1 - u0) * (f0 / (f0 - f1)));
          }
          poly = cut;
        }
      }
    }
  }
  // The screen bounding box of the support: exactly through the face map where the whole
  // support lies in front of the camera, else through A = J^-1 (first order).
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  bool mapped = s.face >= 0;
  if (mapped) {
    const FaceMap& m = maps[s.face];
    for (int vi = 0; vi < poly.n; ++vi) {
      const Vec2& du = poly.v[vi];
      const Vec3 x = m.to_screen * Vec3((s.u + du.x()) * s.texel, (s.v + du.y()) * s.texel, 1.0);
      if (!(x.z() > 0)) {
        mapped = false;
        break;
      }
      x0 = std::min(x0, x.x() / x.z()), x1 = std::max(x1, x.x() / x.z());
      y0 = std::min(y0, x.y() / x.z()), y1 = std::max(y1, x.y() / x.z());
    }
    // The face map, in this level's texels and offset by u_k: rows (S / texel - u_k W, ...).
    // Taken about x_k, so near the splat the numerators are small and floats keep them exact.
    Mat3 r;
    r.row(0) = m.to_texture.row(0) / s.texel - s.u * m.to_texture.row(2);
    r.row(1) = m.to_texture.row(1) / s.texel - s.v * m.to_texture.row(2);
    r.row(2) = m.to_texture.row(2);
    Mat3 shift = Mat3::Identity();
    shift(0, 2) = s.x, shift(1, 2) = s.y;
    r = r * shift;
    for (int c = 0; c < 3; ++c)
      p.rs[c] = static_cast<float>(r(0, c)), p.rt[c] = static_cast<float>(r(1, c)),
      p.rw[c] = static_cast<float>(r(2, c));
    p.exact = true;
    p.depth = m.has_depth;
  }
  {
    // The first-order box bounds it too: beyond the face, a grazing face's plane runs on towards
    // its horizon, where u(x) creeps so slowly that the exact map would paint long streaks from
    // a plane the surface has already left. Near the sample the two boxes agree.
    const Mat2 a = j.inverse();
    double lx0 = 1e300, ly0 = 1e300, lx1 = -1e300, ly1 = -1e300;
    for (int vi = 0; vi < poly.n; ++vi) {
      const Vec2 x = Vec2(s.x, s.y) + a * poly.v[vi];
      lx0 = std::min(lx0, x.x()), lx1 = std::max(lx1, x.x()), ly0 = std::min(ly0, x.y()),
      ly1 = std::max(ly1, x.y());
    }
    if (mapped)
      x0 = std::max(x0, lx0), x1 = std::min(x1, lx1), y0 = std::max(y0, ly0), y1 = std::min(y1, ly1);
    else
      x0 = lx0, x1 = lx1, y0 = ly0, y1 = ly1;
  }
  auto lo = [](double v) { return static_cast<int>(std::clamp(std::ceil(v - 0.5), -1e9, 1e9)); };
  auto hi = [](double v) { return static_cast<int>(std::clamp(std::floor(v - 0.5), -1e9, 1e9)) + 1; };
  p.box = {lo(x0), lo(y0), hi(x1), hi(y1)};
  if (p.clip) {
    // The clipped kernel's mass, |det J| sum_x w(x) over the pixel lattice the splat lands on
    // (the lattice sum of the whole kernel is 1 / |det J|), so the splat still carries weight 1.
    double sum = 0;
    for (int py = p.box.y0; py < p.box.y1; ++py)
      for (int px = p.box.x0; px < p.box.x1; ++px) {
        float ds, dt, inverse_depth;
        if (offset_at(p, s, px + 0.5f, py + 0.5f, ds, dt, inverse_depth) && inside_clip(p, ds, dt))
          sum += kernel.weight(p.fp, ds, dt);
      }
    const double mass = sum * std::abs(j.determinant());
    p.scale = static_cast<float>(1 / std::max(mass, 0.05));
  }
  return p;
}

template <class K>
void splat_tile(const K& kernel, const SplatList& splats, const Prepared<K>* prepared, const uint32_t* first,
                const uint32_t* last, const std::vector<float>& visible_depth, int width, const Tile& tile,
                const SplatOptions& o, std::vector<Accumulator>& acc, uint64_t& evaluations) {
  const int tw = tile.width();
  const float tol = static_cast<float>(o.depth_tolerance);
  for (const uint32_t* it = first; it != last; ++it) {
    const uint32_t index = *it;
    const Splat& s = splats[index];
    const Prepared<K>& p = prepared[index];
    const int x0 = std::max(p.box.x0, tile.x0), x1 = std::min(p.box.x1, tile.x1);
    const int y0 = std::max(p.box.y0, tile.y0), y1 = std::min(p.box.y1, tile.y1);
    for (int py = y0; py < y1; ++py) {
      for (int px = x0; px < x1; ++px) {
        float ds, dt, inverse_depth;
        ++evaluations;
        if (!offset_at(p, s, px + 0.5f, py + 0.5f, ds, dt, inverse_depth) || !inside_clip(p, ds, dt))
          continue;
        const float w = kernel.weight(p.fp, ds, dt) * p.scale;
        if (w == 0.0f) continue;
        Accumulator& a = acc[static_cast<size_t>(py - tile.y0) * tw + (px - tile.x0)];
        const float d = inverse_depth > 0 ? 1 / inverse_depth : 0;
        if (d > 0 && (o.visibility == Visibility::mesh_depth || o.visibility == Visibility::coverage)) {
          const float visible = visible_depth[static_cast<size_t>(py) * width + px];
          if (!std::isfinite(visible) ? o.visibility == Visibility::coverage
                                      : std::abs(d - visible) > tol * visible)
            continue;
        } else if (d > 0 && o.visibility == Visibility::fuzzy) {
          // an epsilon z-buffer (Zwicker et al. 2001), in this tile's fixed order
          if (d < a.z * (1 - tol)) {
            a = Accumulator{};
            a.z = d;
          } else if (d > a.z * (1 + tol)) {
            continue;
          }
          a.z = std::min(a.z, d);
        }
        for (int c = 0; c < 4; ++c) a.wc[c] += w * s.color[c];
        a.w += w;
        a.wn[0] += w * s.nx, a.wn[1] += w * s.ny, a.wn[2] += w * s.nz;
        a.wd += w * d;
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

SplatResult splat_all(const Filter& filter, const SplatList& splats, const std::vector<FaceMap>& maps,
                      const std::vector<float>& visible_depth, int width, int height, const Rgba& background,
                      const SplatOptions& o) {
  SplatResult r;
  const std::vector<Tile> tiles = make_tiles(width, height, kTile);
  const int tiles_x = (width + kTile - 1) / kTile, tiles_y = (height + kTile - 1) / kTile;
  with_kernel(filter, [&](const auto& kernel) {
    using K = std::decay_t<decltype(kernel)>;
    std::vector<Prepared<K>, HugePageAllocator<Prepared<K>>> prepared(splats.size());
    {
      tbb::task_arena arena(resolve_threads(o.threads));
      arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, splats.size(), 4096), [&](const auto& range) {
          for (size_t i = range.begin(); i != range.end(); ++i)
            prepared[i] = prepare(kernel, splats[i], maps, o.support);
        });
      });
    }
    // Binning in splat order, so each tile's list is in global order: count, then fill one
    // flat array (tile t's splats are bin_index[bin_start[t] .. bin_start[t + 1])).
    std::vector<uint32_t> bin_start(tiles.size() + 1, 0);
    auto for_each_tile = [&](const Box& b, auto&& f) {
      const int x0 = std::max(b.x0, 0), x1 = std::min(b.x1, width), y0 = std::max(b.y0, 0),
                y1 = std::min(b.y1, height);
      if (x1 <= x0 || y1 <= y0) return false;
      for (int ty = y0 / kTile; ty <= (y1 - 1) / kTile && ty < tiles_y; ++ty)
        for (int tx = x0 / kTile; tx <= (x1 - 1) / kTile && tx < tiles_x; ++tx) f(ty * tiles_x + tx);
      return true;
    };
    for (uint32_t i = 0; i < splats.size(); ++i) {
      r.clipped += prepared[i].clip;
      if (!for_each_tile(prepared[i].box, [&](int t) { ++bin_start[t + 1]; })) ++r.out_of_view;
    }
    for (size_t t = 0; t < tiles.size(); ++t) bin_start[t + 1] += bin_start[t];
    std::vector<uint32_t, HugePageAllocator<uint32_t>> bin_index(bin_start.back());
    {
      std::vector<uint32_t> fill(bin_start.begin(), bin_start.end() - 1);
      for (uint32_t i = 0; i < splats.size(); ++i)
        for_each_tile(prepared[i].box, [&](int t) { bin_index[fill[t]++] = i; });
    }
    r.color = Image(width, height, Image::Uninitialized{});
    r.weight.assign(static_cast<size_t>(width) * height, 0.0f);
    r.count.assign(r.weight.size(), 0);
    r.normal.assign(r.weight.size(), Vec3::Zero());
    r.depth.assign(r.weight.size(), std::numeric_limits<float>::infinity());
    r.guarded_mask.assign(r.weight.size(), 0);
    std::vector<uint64_t> evaluations(tiles.size(), 0), guarded(tiles.size(), 0);
    parallel_for_tiles(tiles.size(), o.threads, [&](size_t t) {
      const Tile& tile = tiles[t];
      std::vector<Accumulator> acc(static_cast<size_t>(tile.width()) * tile.height());
      splat_tile(kernel, splats, prepared.data(), bin_index.data() + bin_start[t],
                 bin_index.data() + bin_start[t + 1], visible_depth, width, tile, o, acc, evaluations[t]);
      for (int y = tile.y0; y < tile.y1; ++y)
        for (int x = tile.x0; x < tile.x1; ++x) {
          const Accumulator& a = acc[static_cast<size_t>(y - tile.y0) * tile.width() + (x - tile.x0)];
          const size_t i = static_cast<size_t>(y) * width + x;
          r.weight[i] = a.w;
          r.count[i] = a.count;
          const Vec3 n(a.wn[0], a.wn[1], a.wn[2]);
          r.normal[i] = n.norm() > 0 ? Vec3(n.normalized()) : Vec3::Zero();
          if (a.w > 0 && a.wd > 0) r.depth[i] = a.wd / a.w;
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
