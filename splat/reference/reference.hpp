#pragma once
/// `splat reference` for scenes (docs/design.md section 7): N x N stratified samples per pixel through the
/// exact map, coverage included. Each stratum (a, b) is one pass: the scene is rasterized by a
/// camera shifted to the stratum's (jittered) position, so every sample finds its own visible
/// face, not its pixel's; the texture is reconstructed there (Catmull-Rom or Lanczos-4, level 0),
/// shaded at the sample's own normal, or given the background where nothing is hit. The samples
/// are reduced by the pixel filter (gaussian sigma 1/2 px, lanczos3, box) over every pixel whose
/// filter reaches them. Alpha is the filtered coverage. Passes are summed in a fixed order and
/// each is computed per row, so the image is identical for any thread count.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/filters/supersample.hpp"
#include "core/geometry/pixel_window.hpp"
#include "core/image/image.hpp"
#include "splat/scene/scene.hpp"

namespace splat {

struct ReferenceOptions {
  int spp = 16;  ///< N: N x N strata per pixel
  PixelFilter pixel = PixelFilter::gaussian;
  Reconstruction reconstruction = Reconstruction::catmull_rom;
  int threads = 0;
  bool quiet = false;
  /// Not empty: that window of the image alone (its pixels the same bytes as the whole
  /// reference's), the strata rendered over it and the pixel filter's reach around it.
  PixelWindow window;
};

struct ReferenceRender {
  Image color;                       ///< over the background; alpha = filtered coverage
  std::vector<float> undersampled;   ///< 1 where a pixel holds more than N texels along an axis
  uint64_t undersampled_pixels = 0;  ///< of the center pass's covered pixels
  std::vector<uint8_t> covered;      ///< the center pass's coverage and depth: the scene's
  std::vector<float> depth;          ///< boundaries for `compare` and the studies
  std::string description;           ///< "spp=16 pixel=gaussian(sigma=0.5) recon=catmull-rom"
  nlohmann::json stats;
};

ReferenceRender render_reference(const Scene& scene, const ReferenceOptions& options);

}  // namespace splat
