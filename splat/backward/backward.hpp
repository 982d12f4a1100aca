#pragma once
/// Backward mapping over a whole image (docs/design.md section 4): the output split into tiles, each
/// filtered through the map on its own thread. Tiles write only their own pixels and the
/// counters are integers, so the image and the stats are identical for any thread count.

#include <functional>

#include "core/filters/filter.hpp"
#include "core/geometry/pixel_window.hpp"
#include "core/image/image.hpp"

namespace splat {

struct BackwardResult {
  Image image;
  FilterStats stats;
};

class Progress;

/// `progress`, if given, is ticked once per finished tile.
BackwardResult render_backward(const Texture& texture, const ScreenMap& map, const Filter& filter, int width,
                               int height, int threads, Progress* progress = nullptr);

/// The same into `out`, every pixel of which is written: for a caller that allocates and faults
/// in the output beforehand. `out` holds the pixels of `frame` (empty: out's size from (0, 0)),
/// a window of the image in its coordinates, cut into the whole image's tiles.
FilterStats render_backward_into(const Texture& texture, const ScreenMap& map, const Filter& filter,
                                 Image& out, int threads, Progress* progress = nullptr,
                                 const PixelWindow& frame = {});

/// The 32 x 32 tiles of the whole image's grid that meet `frame`, cut to it, row by row.
std::vector<Tile> backward_tiles(const PixelWindow& frame);

/// The same pixels, bit for bit, handed over tile by tile instead of held: each tile is filtered
/// into an image of its own size and passed to emit(tile, pixels) on the thread that made it. A
/// job whose output is 8-bit encodes each tile as it comes and never holds the float image.
FilterStats render_backward_tiles(const Texture& texture, const ScreenMap& map, const Filter& filter,
                                  int width, int height, int threads,
                                  const std::function<void(const Tile&, const Image&)>& emit);

}  // namespace splat
