#pragma once
/// `supersample`, the reference (docs/design.md section 7): n x n stratified samples per pixel area
/// through the exact map, the texture reconstructed at each sample by Catmull-Rom bicubic or
/// Lanczos-4, and reduced by a stated pixel filter: `gaussian` (sigma 1/2 px, radius 3 sigma,
/// less its value at the radius as in pbrt, so it reaches 0 there), `lanczos3`, or `box` (the
/// pixel's own area; it keeps energy above Nyquist, so never rank filters on it alone).
/// Samples are splatted to every pixel whose filter covers them, so each is reconstructed once
/// per tile. Jitter comes from a hash of the pixel and stratum: identical for any thread count.
/// Samples that map nowhere carry no weight; a pixel none of whose samples maps anywhere is zero.
/// A pixel whose footprint holds more texels per axis than n is counted as undersampled.

#include <memory>
#include <string>

#include "core/filters/filter.hpp"
#include "core/filters/filter_entry.hpp"
#include "core/filters/kernel1d.hpp"

namespace splat {

enum class PixelFilter { gaussian, lanczos3, box };
enum class Reconstruction { catmull_rom, lanczos4 };
PixelFilter parse_pixel_filter(const std::string& name, const std::string& where);
Reconstruction parse_reconstruction(const std::string& name, const std::string& where);

class SupersampleFilter : public Filter {
 public:
  SupersampleFilter(int n, PixelFilter pixel, Reconstruction reconstruction, bool jitter);
  std::string to_string() const override;
  void render(const Texture& texture, const ScreenMap& map, const Tile& tile, TileOutput out,
              FilterStats& stats) const override;

  /// The pixel filter's value at offset d (pixels) along one axis, and its radius.
  double pixel_weight(double d) const;
  double pixel_radius() const;
  /// The texture reconstructed at u (level 0, with the texture's addressing).
  Rgba reconstruct(const Texture& texture, const Vec2& u) const;

 private:
  int m_n;
  PixelFilter m_pixel;
  Reconstruction m_reconstruction;
  bool m_jitter;
  std::shared_ptr<const WindowedSinc> m_lanczos3, m_lanczos4;
};

/// The registry's `supersample`: the reference as a filter of a warp.
FilterEntry supersample_entry();

}  // namespace splat
