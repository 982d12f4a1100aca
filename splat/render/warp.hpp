#pragma once
/// A 2D warp of an image by a homography (output pixel -> input pixel, Eq. 1), by either mapping:
/// the job of `splat warp`, of `splat reference` for warps, and of the Python module's
/// `splat.warp`, so that the three give the same pixels.

#include <string>

#include <nlohmann/json.hpp>

#include "core/filters/filter.hpp"
#include "core/geometry/homography.hpp"
#include "core/texture/texture.hpp"
#include "splat/scene/render_policies.hpp"

namespace splat {

struct WarpSettings {
  bool forward = false;
  Normalization normalization = Normalization::normalize;  ///< forward
  SplatSupport splat_support = SplatSupport::footprint;    ///< forward
  int threads = 0;
};

struct WarpOutput {
  Image image;
  FilterStats stats;
  nlohmann::json forward_stats;  ///< forward: samples, culled, kernel evaluations, guarded pixels
};

/// A UsageError (naming `where`) unless w = h31 x + h32 y + h33 is positive at all four corners
/// of the width x height output: otherwise the map's horizon crosses the output and the far side
/// maps to points behind the viewer, usually a homography given the wrong way round.
void check_horizon(const Homography& h, int width, int height, const std::string& where);

/// The warp of `texture` (the filter prepared for it) to width x height.
WarpOutput warp_image(const Texture& texture, const Homography& h, const Filter& filter, int width,
                      int height, const WarpSettings& settings);

}  // namespace splat
