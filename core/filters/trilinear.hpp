#pragma once
/// `trilinear`: OpenGL-style MIP-mapping (Williams 1983). lambda = log2 of the longer of J's
/// columns (the lengths in texels of one pixel step along screen x and y), bilinear inside the
/// two nearest levels of the box-filtered pyramid, linear between them. Backward only.

#include "core/filters/filter.hpp"
#include "core/filters/filter_entry.hpp"

namespace splat {

class TrilinearFilter : public Filter {
 public:
  std::string to_string() const override { return "trilinear"; }
  void render(const Texture& texture, const ScreenMap& map, const Tile& tile, TileOutput out,
              FilterStats& stats) const override;
  /// The level of detail lambda for a Jacobian (may be negative: magnification).
  static double level_of_detail(const Mat2& jacobian);
};

/// The registry's `trilinear`.
FilterEntry trilinear_entry();

}  // namespace splat
