#pragma once
/// Tile-parallel execution on a fixed number of threads (TBB). Each tile's work is independent
/// and its result lands in its own pixels, so output is identical for any thread count.

#include <algorithm>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace splat {

/// A pixel rectangle [x0, x1) x [y0, y1).
struct Tile {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
};

/// Tiles of `tile_size` covering width x height, in row-major order.
inline std::vector<Tile> make_tiles(int width, int height, int tile_size) {
  std::vector<Tile> tiles;
  for (int y = 0; y < height; y += tile_size)
    for (int x = 0; x < width; x += tile_size)
      tiles.push_back({x, y, std::min(x + tile_size, width), std::min(y + tile_size, height)});
  return tiles;
}

/// 0 threads means all hardware threads.
inline int resolve_threads(int threads) {
  return threads > 0 ? threads : std::max(1, tbb::this_task_arena::max_concurrency());
}

/// Runs f on `threads` threads: in the caller's arena when it has that many (a render's stages
/// then share one set of workers), else in an arena of its own. A fresh arena per call made the
/// workers move from arena to arena at every wave of samples and batch of splats: the forward
/// render's sampling was slower on two threads than on one.
template <class F>
void in_arena(int threads, F&& f) {
  const int n = resolve_threads(threads);
  if (tbb::this_task_arena::max_concurrency() == n) {
    f();
  } else {
    tbb::task_arena arena(n);
    arena.execute(f);
  }
}

/// Faults in the pages of the `bytes` at p from `threads` threads, one byte a page, each 2 MiB
/// (a huge page) by one thread. On this project's virtual machine the first touch of a page the
/// host has not yet backed runs at about 0.6 GB/s on one thread and 1 GB/s on two, against
/// 15 GB/s once touched. The bytes are left unspecified: for storage about to be overwritten.
inline void touch_pages(void* p, size_t bytes, int threads) {
  volatile char* b = static_cast<char*>(p);  // volatile: the stores are there for their faults
  const size_t chunk = size_t(2) << 20, page = 4096;
  in_arena(threads, [&] {
    tbb::parallel_for(size_t(0), (bytes + chunk - 1) / chunk, [&](size_t c) {
      for (size_t i = c * chunk; i < std::min(bytes, (c + 1) * chunk); i += page) b[i] = 0;
    });
  });
}

/// v = n copies of value, the fresh buffer's pages faulted in from `threads` threads first: a
/// serial fill of a per-pixel buffer is mostly its first touch, which then runs on one core.
template <class T, class A>
void assign_touched(std::vector<T, A>& v, size_t n, const T& value, int threads) {
  if (v.capacity() < n) {
    std::vector<T, A>().swap(v);
    v.reserve(n);
    touch_pages(v.data(), n * sizeof(T), threads);  // through char: the storage holds no objects yet
  }
  v.assign(n, value);
}

/// Calls f(tile_index) for every tile on `threads` threads; f must only write its own tile.
template <class F>
void parallel_for_tiles(size_t tile_count, int threads, F&& f) {
  in_arena(threads, [&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, tile_count, 1), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t i = r.begin(); i != r.end(); ++i) f(i);
    });
  });
}

}  // namespace splat
