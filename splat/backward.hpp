#pragma once
/// Backward mapping over a whole image (DESIGN section 4): the output split into tiles, each
/// filtered through the map on its own thread. Tiles write only their own pixels and the
/// counters are integers, so the image and the stats are identical for any thread count.

#include "filter.hpp"
#include "image.hpp"

namespace splat {

struct BackwardResult {
  Image image;
  FilterStats stats;
};

class Progress;

/// `progress`, if given, is ticked once per finished tile.
BackwardResult render_backward(const Texture& texture, const ScreenMap& map, const Filter& filter, int width,
                               int height, int threads, Progress* progress = nullptr);

}  // namespace splat
