#include "splat/backward/backward.hpp"

#include "core/base/parallel.hpp"
#include "core/base/progress.hpp"

#include <algorithm>

namespace splat {

namespace {
// 32 x 32 pixels: small enough to balance two cores near a horizon, where cost per pixel varies
// by orders of magnitude, large enough that per-tile overhead (the supersampler's apron) is small.
constexpr int kTileSize = 32;
}  // namespace

BackwardResult render_backward(const Texture& texture, const ScreenMap& map, const Filter& filter, int width,
                               int height, int threads, Progress* progress) {
  // Every filter writes every pixel of its tile, so the image starts unset.
  BackwardResult result{Image(width, height, Image::Uninitialized{}), {}};
  result.stats = render_backward_into(texture, map, filter, result.image, threads, progress);
  return result;
}

std::vector<Tile> backward_tiles(const PixelWindow& frame) {
  std::vector<Tile> tiles;
  for (int y = frame.y0 / kTileSize * kTileSize; y < frame.y1; y += kTileSize)
    for (int x = frame.x0 / kTileSize * kTileSize; x < frame.x1; x += kTileSize)
      tiles.push_back({std::max(x, frame.x0), std::max(y, frame.y0), std::min(x + kTileSize, frame.x1),
                       std::min(y + kTileSize, frame.y1)});
  return tiles;
}

FilterStats render_backward_into(const Texture& texture, const ScreenMap& map, const Filter& filter,
                                 Image& out, int threads, Progress* progress, const PixelWindow& frame) {
  const PixelWindow f = frame.empty() ? PixelWindow{0, 0, out.width(), out.height()} : frame;
  const std::vector<Tile> tiles = backward_tiles(f);
  std::vector<FilterStats> tile_stats(tiles.size());
  parallel_for_tiles(tiles.size(), threads, [&](size_t i) {
    filter.render(texture, map, tiles[i], TileOutput(out, f.x0, f.y0), tile_stats[i]);
    if (progress) progress->tick();
  });
  FilterStats stats;
  for (const FilterStats& s : tile_stats) stats.merge(s);
  return stats;
}

FilterStats render_backward_tiles(const Texture& texture, const ScreenMap& map, const Filter& filter,
                                  int width, int height, int threads,
                                  const std::function<void(const Tile&, const Image&)>& emit) {
  const std::vector<Tile> tiles = make_tiles(width, height, kTileSize);
  std::vector<FilterStats> tile_stats(tiles.size());
  parallel_for_tiles(tiles.size(), threads, [&](size_t i) {
    const Tile& t = tiles[i];
    Image pixels(t.width(), t.height(), Image::Uninitialized{});
    filter.render(texture, map, t, TileOutput(pixels, t.x0, t.y0), tile_stats[i]);
    emit(t, pixels);
  });
  FilterStats stats;
  for (const FilterStats& s : tile_stats) stats.merge(s);
  return stats;
}

}  // namespace splat
