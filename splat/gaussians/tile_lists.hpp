#pragma once
/// The Gaussian compositors' tiles (3DGS's 16 pixels) and the binning of Gaussians to the tiles
/// their squares meet, each tile's list in compositing order. Internal to splat/gaussians/.

#include <algorithm>
#include <cstdint>
#include <vector>

namespace splat {

constexpr int kGaussianTile = 16;

/// Tile (tx, ty) of a tiles_x x tiles_y grid at index ty tiles_x + tx: the indices index(k) of
/// items k = 0 .. n - 1, in that order, whose square (x0, y0, x1, y1) = square(k) meets it.
template <class Square, class Index>
std::vector<std::vector<uint32_t>> square_tile_lists(size_t n, int tiles_x, int tiles_y, Square&& square,
                                                     Index&& index) {
  std::vector<std::vector<uint32_t>> lists(static_cast<size_t>(tiles_x) * tiles_y);
  for (size_t k = 0; k < n; ++k) {
    int x0, y0, x1, y1;
    square(k, x0, y0, x1, y1);
    for (int ty = std::max(0, y0 / kGaussianTile); ty <= std::min(tiles_y - 1, (y1 - 1) / kGaussianTile);
         ++ty)
      for (int tx = std::max(0, x0 / kGaussianTile); tx <= std::min(tiles_x - 1, (x1 - 1) / kGaussianTile);
           ++tx)
        lists[static_cast<size_t>(ty) * tiles_x + tx].push_back(index(k));
  }
  return lists;
}

}  // namespace splat
