// The tile pipeline (docs/design.md section 5, steps 3-4): splats cut into batches, each batch
// prepared (or deferred to its tile) and binned while the one before is splatted, tile-parallel,
// each tile taking its splats in global order.

#include <algorithm>
#include <type_traits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include "core/filters/kernels.hpp"
#include "splat/forward/splat_prepare_batch.hpp"
#include "splat/forward/splatter_impl.hpp"

namespace splat {

namespace splatting {

namespace {

// Adds the prepared splat's part in the tile to the sums.
template <class K>
void splat_one(const K& kernel, const Prepared<K>& p, const Sums& sums, const Tile& tile,
               const SplatOptions& o, TileCounts& counts) {
  const float tol = static_cast<float>(o.depth_tolerance);
  const bool depth_test = o.visibility == Visibility::mesh_depth || o.visibility == Visibility::coverage;
  const Splat& s = *p.splat;
  const int x0 = std::max(p.box.x0, tile.x0), x1 = std::min(p.box.x1, tile.x1);
  const int y0 = std::max(p.box.y0, tile.y0), y1 = std::min(p.box.y1, tile.y1);
  const int bw = x1 - x0, bh = y1 - y0;
  if (bw <= 0 || bh <= 0) return;
  // Pass 1: the weights (and inverse depths) of the support's part in this tile: the pixel
  // centers of all its rows, then their offsets in one vectorized loop (an offset off the
  // support is made far, where every kernel is zero), then the kernel's table lookups in one
  // call. A minified splat's rows are a few pixels long, too short for a loop each.
  constexpr int kMost = kTile * kTile + kLanes;  // the last row's batch may run past the tile
  float dx[kMost], dy[kMost], ds[kMost], dt[kMost], weight[kMost], depth[kMost];
  int16_t row_a[kTile], row_b[kTile];
  int k = 0;
  for (int r = 0; r < bh; ++r) row_a[r] = row_b[r] = 0;
  for_each_span(p, x0, x1, y0, y1, [&](int py, int xa, int xb) {
    row_a[py - y0] = static_cast<int16_t>(xa), row_b[py - y0] = static_cast<int16_t>(xb);
    row_centers(s, xa, py, xb - xa, dx + k, dy + k);
    k += xb - xa;
  });
  offsets(p, s, dx, dy, k, ds, dt, depth);
  offset_weights(kernel, p, ds, dt, weight, k);
  counts.evaluations += k;
  const float scale = (p.scale > 0 ? p.scale : clip_scale(lattice_sum(weight, k), p.det)) * s.share;
  // Pass 2: the sums, a block of a row at a time (add_rows); the fuzzy z-buffer's pixel by pixel.
  float* __restrict zbuf = sums.z;
  SplatAdd add{s.color.r, s.color.g, s.color.b, s.color.a, s.nx, s.ny, s.nz};
  add.depth_test = depth_test, add.coverage = o.visibility == Visibility::coverage, add.tol = tol;
  add.back = p.back;
  if (!zbuf) return add_rows(sums, {y0, bh, row_a, row_b, weight, depth}, scale, add);
  k = 0;
  for (int py = y0; py < y1; ++py) {
    for (int px = row_a[py - y0]; px < row_b[py - y0]; ++px, ++k) {
      const float w = weight[k] * scale;
      if (w == 0.0f) continue;
      const float d = depth[k];
      if (d > 0) {
        // an epsilon z-buffer (Zwicker et al. 2001), in this tile's fixed order
        float& z = zbuf[sums.index(px, py)];
        if (d < z * (1 - tol)) {
          clear_pixel(sums, px, py);
          z = d;
        } else if (d > z * (1 + tol)) {
          continue;
        }
        z = std::min(z, d);
      }
      add_pixel(sums, px, py, w, d, add);
    }
  }
}

// The tile's splats in their global order: the batch's prepared ones from their slots, the
// deferred ones prepared here.
template <class K>
void splat_tile(const K& kernel, const Rough<K>* rough, const Prepared<K>* prepared, const uint32_t* first,
                const uint32_t* last, const std::vector<FaceMap>& maps, SplatSupport support,
                double face_reach, int width, int height, const Sums& sums, const Tile& tile,
                const SplatOptions& o, TileCounts& tile_counts) {
  // Counted here and stored once: the tiles' counts share cache lines, and a store per splat
  // into a line the other thread's tile was also storing into cost a miss each time.
  TileCounts counts = tile_counts;
  Prepared<K> local[batch::kWidth];
  for (const uint32_t* it = first; it != last;) {
    if (!rough[*it].deferred) {
      splat_one(kernel, prepared[*it++], sums, tile, o, counts);
      continue;
    }
    // A run of deferred splats, prepared batch::kWidth at a time and splatted in their order.
    const Splat* splats[batch::kWidth];
    const typename K::Footprint* fps[batch::kWidth];
    int n = 0;
    for (; it != last && n < batch::kWidth && rough[*it].deferred; ++it, ++n)
      splats[n] = rough[*it].splat, fps[n] = &rough[*it].fp;
    Prepared<K>* into[batch::kWidth];
    for (int i = 0; i < n; ++i) into[i] = &local[i];
    prepare_batch(kernel, splats, fps, n, maps, support, face_reach, width, height, into);
    for (int i = 0; i < n; ++i) {
      counts.clipped += local[i].clip;
      counts.cut_to_face += local[i].cut;
      const Box& b = local[i].box;
      if (std::min(b.x1, width) <= std::max(b.x0, 0) || std::min(b.y1, height) <= std::max(b.y0, 0))
        ++counts.out_of_view;
      splat_one(kernel, local[i], sums, tile, o, counts);
    }
  }
  tile_counts = counts;
}

}  // namespace

}  // namespace splatting

namespace {

using namespace splatting;

template <class K>
struct KernelSplatter final : Splatter::Impl {
  KernelSplatter(const K& kernel, const std::vector<FaceMap>& maps, const std::vector<float>& visible_depth,
                 int width, int height, const SplatOptions& o)
      : Impl(maps, visible_depth, width, height, o), kernel(kernel), face_reach(reach_past_face(kernel)) {}

  // Splats go through in batches of at most kBatch, two in flight: while the tiles splat one
  // batch, the next is prepared, so the threads stay busy when a batch lands on few tiles (a
  // receding plane's far rows: thousands of texels in a handful of tiles). Batches are
  // splatted one after another, so each tile still takes its splats in global order.
  static constexpr size_t kBatch = 1 << 12;

  struct Batch {
    std::vector<std::span<const Splat>> parts;
  };

  void add(std::span<const std::span<const Splat>> parts) override {
    // Cut the parts into batches.
    size_t count = 0, in_batch = 0;
    auto next = [&]() -> Batch& {
      if (count == batches.size()) batches.emplace_back();
      Batch& b = batches[count++];
      b.parts.clear();
      return b;
    };
    Batch* current = nullptr;
    for (std::span<const Splat> part : parts)
      while (!part.empty()) {
        if (!current || in_batch == kBatch) current = &next(), in_batch = 0;
        const size_t take = std::min(part.size(), kBatch - in_batch);
        current->parts.push_back(part.first(take));
        part = part.subspan(take), in_batch += take;
      }
    if (count == 0) return;
    // Two buffers of prepared splats: batch i is prepared into buffer i % 2.
    auto prepare_batch = [&](Batch& b, Buffer& buffer) {
      size_t n = 0;
      for (const auto& part : b.parts) n += part.size();
      buffer.prepared.resize(n);
      buffer.rough.resize(n);
      tbb::task_group g;
      size_t base = 0;
      for (const auto& part : b.parts) {
        g.run([&, part, base] {
          tbb::parallel_for(tbb::blocked_range<size_t>(0, part.size(), 1024), [&](const auto& range) {
            // The splats not deferred, prepared batch::kWidth at a time into their slots.
            Rough<K>* roughs[batch::kWidth];
            Prepared<K>* into[batch::kWidth];
            int n = 0;
            for (size_t i = range.begin(); i != range.end(); ++i) {
              if (!rough_or_defer(part[i], buffer.rough[base + i])) continue;
              roughs[n] = &buffer.rough[base + i], into[n] = &buffer.prepared[base + i];
              if (++n == batch::kWidth) prepare_slots(roughs, into, n);
            }
            prepare_slots(roughs, into, n);
          });
        });
        base += part.size();
      }
      g.wait();
    };
    const Sums s = sums();
    auto splat_batch = [&](const Buffer& buffer) {
      const Bins& b = buffer.bins;
      tbb::parallel_for(
          tbb::blocked_range<size_t>(0, b.active.size(), 1),
          [&](const auto& range) {
            for (size_t a = range.begin(); a != range.end(); ++a) {
              const uint32_t t = b.active[a];
              splat_tile(kernel, buffer.rough.data(), buffer.prepared.data(), b.index.data() + b.start[t],
                         b.index.data() + b.start[t + 1], maps, o.support, face_reach, width, height, s,
                         tiles[t], o, counts[t]);
            }
          },
          tbb::simple_partitioner());
    };
    in_arena(o.threads, [&] {
      prepare_batch(batches[0], buffers[0]);
      bin(buffers[0].rough, buffers[0].bins);
      for (size_t i = 1; i <= count; ++i) {
        tbb::task_group g;
        if (i < count)  // the binning's counters are touched by this task alone
          g.run([&] {
            prepare_batch(batches[i], buffers[i % 2]);
            bin(buffers[i % 2].rough, buffers[i % 2].bins);
          });
        splat_batch(buffers[(i - 1) % 2]);
        g.wait();
      }
    });
  }

  // A splat meeting one tile is deferred to it; any other is prepared into its slot
  // (prepare_slots): true for those. A window's render culls here too: a splat whose box misses
  // the window adds to none of its pixels (each pixel's sums are its own), so it is not prepared
  // and counts as out of view.
  bool rough_or_defer(const Splat& s, Rough<K>& rough) const {
    rough.splat = &s;
    rough.deferred = false;
    Box b;
    if (rough_box(kernel, s, rough.fp, b)) {
      const int x0 = std::max(b.x0, 0), x1 = std::min(b.x1, width), y0 = std::max(b.y0, 0),
                y1 = std::min(b.y1, height);
      if (std::min(x1, view.x1) <= std::max(x0, view.x0) || std::min(y1, view.y1) <= std::max(y0, view.y0)) {
        rough.box = {0, 0, 0, 0}, rough.clip = rough.cut = false;  // its prepared box would miss too
        return false;
      }
      if (x0 / kTile == (x1 - 1) / kTile && y0 / kTile == (y1 - 1) / kTile) {
        rough.box = {x0, y0, x1, y1}, rough.deferred = true, rough.clip = rough.cut = false;
        return false;
      }
    }
    return true;
  }

  // The n splats not deferred prepared into their slots, their rough boxes set from them.
  void prepare_slots(Rough<K>* const* roughs, Prepared<K>* const* into, int& n) const {
    if (n == 0) return;
    const Splat* splats[batch::kWidth];
    const typename K::Footprint* fps[batch::kWidth];
    for (int i = 0; i < n; ++i) splats[i] = roughs[i]->splat, fps[i] = &roughs[i]->fp;
    prepare_batch(kernel, splats, fps, n, maps, o.support, face_reach, width, height, into);
    for (int i = 0; i < n; ++i)
      roughs[i]->box = into[i]->box, roughs[i]->clip = into[i]->clip, roughs[i]->cut = into[i]->cut;
    n = 0;
  }

  struct Buffer {
    std::vector<Prepared<K>, HugePageAllocator<Prepared<K>>> prepared;
    std::vector<Rough<K>> rough;
    Bins bins;
  };

  const K kernel;
  const double face_reach;
  std::vector<Batch> batches;  ///< reused by every add(), as are the buffers
  Buffer buffers[2];
};

}  // namespace

Splatter::Splatter(const Filter& filter, const std::vector<FaceMap>& maps,
                   const std::vector<float>& visible_depth, int width, int height,
                   const SplatOptions& options) {
  if (!visit_kernel_filter(filter, [&](const auto& kf) {
        using K = std::decay_t<decltype(kf.kernel())>;
        m_impl =
            std::make_unique<KernelSplatter<K>>(kf.kernel(), maps, visible_depth, width, height, options);
      }))
    throw std::logic_error("not a splattable filter: " + filter.to_string());
}

}  // namespace splat
