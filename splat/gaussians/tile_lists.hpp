#pragma once
/// The Gaussian compositors' tiles (3DGS's 16 pixels) and the binning of Gaussians to the tiles
/// their squares meet, each tile's list in compositing order. Internal to splat/gaussians/.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

namespace splat {

constexpr int kGaussianTile = 16;

/// The least of qa x^2 + qb x y + qc y^2 (positive definite) over x in [xa, xb], y in [ya, yb]:
/// at the origin if the box holds it, else on an edge, each edge's least in closed form.
inline double least_over(double qa, double qb, double qc, double xa, double xb, double ya, double yb) {
  if (xa <= 0 && 0 <= xb && ya <= 0 && 0 <= yb) return 0;
  auto e = [&](double x, double y) { return qa * x * x + qb * x * y + qc * y * y; };
  double least = std::numeric_limits<double>::infinity();
  for (const double x : {xa, xb}) least = std::min(least, e(x, std::clamp(-qb * x / (2 * qc), ya, yb)));
  for (const double y : {ya, yb}) least = std::min(least, e(std::clamp(-qb * y / (2 * qa), xa, xb), y));
  return least;
}

/// Tile (tx, ty) of a tiles_x x tiles_y grid at index ty tiles_x + tx: the indices index(k) of
/// items k = 0 .. n - 1, in that order, whose square (x0, y0, x1, y1) = square(k) meets it and,
/// with `meets`, for which meets(k, x0, x1, y0, y1) holds of the square's pixels in the tile.
template <class Square, class Index, class Meets>
std::vector<std::vector<uint32_t>> square_tile_lists(size_t n, int tiles_x, int tiles_y, Square&& square,
                                                     Index&& index, Meets&& meets) {
  std::vector<std::vector<uint32_t>> lists(static_cast<size_t>(tiles_x) * tiles_y);
  for (size_t k = 0; k < n; ++k) {
    int x0, y0, x1, y1;
    square(k, x0, y0, x1, y1);
    for (int ty = std::max(0, y0 / kGaussianTile); ty <= std::min(tiles_y - 1, (y1 - 1) / kGaussianTile);
         ++ty)
      for (int tx = std::max(0, x0 / kGaussianTile); tx <= std::min(tiles_x - 1, (x1 - 1) / kGaussianTile);
           ++tx)
        if (meets(k, std::max(x0, tx * kGaussianTile), std::min(x1, (tx + 1) * kGaussianTile),
                  std::max(y0, ty * kGaussianTile), std::min(y1, (ty + 1) * kGaussianTile)))
          lists[static_cast<size_t>(ty) * tiles_x + tx].push_back(index(k));
  }
  return lists;
}
template <class Square, class Index>
std::vector<std::vector<uint32_t>> square_tile_lists(size_t n, int tiles_x, int tiles_y, Square&& square,
                                                     Index&& index) {
  return square_tile_lists(n, tiles_x, tiles_y, square, index,
                           [](size_t, int, int, int, int) { return true; });
}

}  // namespace splat
