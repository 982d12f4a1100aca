#pragma once
/// The nearest surfel disc at each pixel center (docs/points.md): the ray through the center of
/// pixel (x, y) against every front-facing disc |q - c| <= r on the plane n.(q - c) = 0, the
/// nearest hit kept. The forward renderer's visibility splatting takes its depth; the reference
/// takes its surfel, per stratum, as it takes a mesh's visible face.

#include <cstdint>
#include <vector>

#include "mesh/camera/camera.hpp"
#include "mesh/data/point_cloud.hpp"

namespace splat {

/// The planes hold the pixels of `frame` (the whole image, or a window of it), row by row, as
/// GBuffer's do.
struct SurfelRaster {
  PixelWindow frame;
  int width = 0, height = 0;    ///< the frame's
  std::vector<float> depth;     ///< d = -z in camera space; +inf where no disc is hit
  std::vector<int32_t> object;  ///< the index given with the cloud, -1 where none
  std::vector<int32_t> surfel;  ///< the surfel's index in its cloud

  size_t index(int x, int y) const { return static_cast<size_t>(y - frame.y0) * width + (x - frame.x0); }
};

/// An empty raster of the camera's `window` (empty: the whole image).
SurfelRaster empty_surfel_raster(const Camera& camera, const PixelWindow& window = {});

/// Adds the cloud's discs (tagged `object`) to the raster, a nearer hit replacing a farther one;
/// at equal depth the earlier object and surfel stay, so the raster is the same for any order of
/// rows. Discs facing away or reaching behind the near plane are left out. Only the raster's
/// frame is hit, each pixel as in the whole image's raster (rasterize's windows, raster.hpp).
void rasterize_surfels(const Camera& camera, const PointCloud& cloud, int32_t object, SurfelRaster& raster,
                       int threads = 0);

/// Every cloud of `clouds` (pointers, null for an object that is none), tagged by its index;
/// an empty raster (no pixels) if there is none; a raster of `window` (empty: the whole image).
SurfelRaster rasterize_clouds(const Camera& camera, const std::vector<const PointCloud*>& clouds,
                              int threads = 0, const PixelWindow& window = {});

}  // namespace splat
