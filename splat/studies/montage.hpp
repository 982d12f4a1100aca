#pragma once
/// Labeled montages for the studies: panels in a grid, each with a title and a caption (its
/// scores) drawn below it in DejaVuSans through OIIO's render_text, and zoomed insets.

#include <string>
#include <vector>

#include "core/filters/filter.hpp"
#include "core/image/image.hpp"

namespace splat {

struct Panel {
  Image image;  ///< linear RGBA; panels may differ in size (each cell is the largest)
  std::string title, caption;
};

/// A grid of `columns` cells on a dark background; linear, to be written as PNG (sRGB).
Image make_montage(const std::vector<Panel>& panels, int columns);

/// Pastes the `region` of `image`, magnified `factor` times (nearest, so texels stay visible),
/// into its bottom-right corner with a white frame, and frames the region itself.
void add_inset(Image& image, const Tile& region, int factor);

}  // namespace splat
