#pragma once
/// The splatter's state (splatter.hpp): the per-pixel sums, the screen tiles and their counts,
/// and the binning of a batch of splats into the tiles. The tile pipeline (splat_tiles.cpp) adds
/// to it, the normalization (splat_normalize.cpp) finishes it. Internal to the splatter.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include <tbb/parallel_for.h>

#include "core/base/huge_pages.hpp"
#include "core/base/parallel.hpp"
#include "splat/forward/splat_support.hpp"

namespace splat {

namespace splatting {

// What a tile's splatting counts, summed over the tiles when the splatter finishes.
struct TileCounts {
  uint64_t evaluations = 0, clipped = 0, out_of_view = 0, cut_to_face = 0;
};

}  // namespace splatting

struct Splatter::Impl {
  virtual ~Impl() = default;
  virtual void add(std::span<const std::span<const Splat>> parts) = 0;

  Impl(const std::vector<FaceMap>& maps, const std::vector<float>& visible_depth, int width, int height,
       const SplatOptions& o)
      : maps(maps),
        visible_depth(visible_depth),
        width(width),
        height(height),
        o(o),
        frame(splat_frame(o.window, width, height)),
        tiles(frame_tiles(frame)),
        tiles_x((frame.width() + splatting::kTile - 1) / splatting::kTile),
        counts(tiles.size()),
        view{frame.x0, frame.y0, frame.x1, frame.y1} {
    if (!o.window.empty()) view = {o.window.x0, o.window.y0, o.window.x1, o.window.y1};
    // The sums start at zero; their 40 B a pixel are faulted in on every thread first.
    const int fw = frame.width(), fh = frame.height();
    const size_t n = static_cast<size_t>(fw) * fh;
    r.color = Image(fw, fh, Image::Uninitialized{});
    in_arena(o.threads,
             [&] { tbb::parallel_for(0, fh, [&](int y) { std::fill_n(r.color.row(y), fw, Rgba{}); }); });
    assign_touched(r.weight, n, 0.0f, o.threads);
    assign_touched(r.landed, n, uint8_t{0}, o.threads);
    if (o.count) assign_touched(r.count, n, 0u, o.threads);
    if (o.sum_normal) assign_touched(r.normal, n, Vec3f(Vec3f::Zero()), o.threads);
    if (o.sum_depth) assign_touched(r.depth, n, 0.0f, o.threads);
    if (o.visibility == Visibility::fuzzy)
      assign_touched(z, n, std::numeric_limits<float>::infinity(), o.threads);
  }

  // The frame's screen tiles, in the image's coordinates, row by row.
  static std::vector<Tile> frame_tiles(const PixelWindow& f) {
    std::vector<Tile> t;
    for (int y = f.y0; y < f.y1; y += splatting::kTile)
      for (int x = f.x0; x < f.x1; x += splatting::kTile)
        t.push_back({x, y, std::min(x + splatting::kTile, f.x1), std::min(y + splatting::kTile, f.y1)});
    return t;
  }

  // The color image's and the normals' bytes hold the blocked sums until finish().
  Sums sums() {
    return {reinterpret_cast<float*>(r.color.data()),
            r.weight.data(),
            r.landed.data(),
            o.count ? r.count.data() : nullptr,
            o.sum_normal ? r.normal.data()->data() : nullptr,
            o.sum_depth ? r.depth.data() : nullptr,
            z.empty() ? nullptr : z.data(),
            visible_depth.data(),
            frame.x0,
            frame.y0,
            frame.width()};
  }

  // Calls f(t) for every tile the pixel box meets; false if it meets none (out of view).
  template <class F>
  bool for_each_tile(const splatting::Box& b, F&& f) const {
    const int x0 = std::max(b.x0, frame.x0), x1 = std::min(b.x1, frame.x1), y0 = std::max(b.y0, frame.y0),
              y1 = std::min(b.y1, frame.y1);
    if (x1 <= x0 || y1 <= y0) return false;
    constexpr int k = splatting::kTile;
    for (int ty = (y0 - frame.y0) / k; ty <= (y1 - 1 - frame.y0) / k; ++ty)
      for (int tx = (x0 - frame.x0) / k; tx <= (x1 - 1 - frame.x0) / k; ++tx) f(ty * tiles_x + tx);
    return true;
  }

  // One batch's binning: tile t's splats are index[start[t] .. start[t + 1]), in splat order,
  // so each tile's list is in global order; `active` lists the tiles that got any.
  struct Bins {
    std::vector<uint32_t> start, fill, active;
    std::vector<uint32_t, HugePageAllocator<uint32_t>> index;
  };

  // Count, then fill one flat array.
  template <class R>
  void bin(const R& rough, Bins& b) {
    b.start.assign(tiles.size() + 1, 0);
    for (const auto& p : rough) {
      r.clipped += p.clip, r.cut_to_face += p.cut;
      if (!for_each_tile(p.box, [&](int t) { ++b.start[t + 1]; })) ++r.out_of_view;
    }
    b.active.clear();
    for (size_t t = 0; t < tiles.size(); ++t) {
      if (b.start[t + 1] > 0) b.active.push_back(static_cast<uint32_t>(t));
      b.start[t + 1] += b.start[t];
    }
    b.index.resize(b.start.back());
    b.fill.assign(b.start.begin(), b.start.end() - 1);
    for (uint32_t i = 0; i < rough.size(); ++i)
      for_each_tile(rough[i].box, [&](int t) { b.index[b.fill[t]++] = i; });
    // The busiest tiles first, so the batch does not end on one thread with a long tile while
    // the other waits (the order of the tiles changes no sum: each takes its splats in order).
    std::stable_sort(b.active.begin(), b.active.end(), [&](uint32_t s, uint32_t t) {
      return b.start[s + 1] - b.start[s] > b.start[t + 1] - b.start[t];
    });
  }

  SplatResult finish(const Rgba& background);

  const std::vector<FaceMap>& maps;
  const std::vector<float>& visible_depth;
  const int width, height;
  const SplatOptions o;
  const PixelWindow frame;  ///< the pixels the sums hold: splat_frame(o.window)
  const std::vector<Tile> tiles;
  const int tiles_x;
  SplatResult r;
  std::vector<float> z;
  std::vector<splatting::TileCounts> counts;
  splatting::Box view;  ///< the pixels rendered: the window, or the image
};

}  // namespace splat
