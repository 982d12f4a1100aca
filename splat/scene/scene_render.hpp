#pragma once
/// What a render of a scene takes besides the scene, and what it gives: the shaded color and the
/// per-pixel maps (AOVs) both mappings fill, the forward mapping's sums, and the stats.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/geometry/pixel_window.hpp"
#include "core/image/image.hpp"
#include "splat/scene/scene.hpp"

namespace splat {

/// The per-pixel planes a render keeps beside color and weight. A forward render sums each into
/// its own buffer at every pixel a splat reaches (bytes a pixel and adds a splat's pixel), so
/// the CLI and the Python module keep only those their AOVs ask for (planes_for_aovs); shading
/// keeps the normals it needs either way. A plane not kept is left empty in SceneRender.
struct RenderPlanes {
  bool depth = true, normal = true, count = true;
};

struct SceneRenderOptions {
  std::string filter_spec;   ///< overrides the scene's render.filter when not empty (a mesh's, a cloud's)
  std::string filter_where;  ///< where the spec came from
  int threads = 0;
  bool quiet = false;
  RenderPlanes planes;
  /// Not empty: render_scene renders this window of the camera's image alone, its pixels the
  /// same bytes as those of the whole render, and returns images of its size. Its buffers are
  /// the window's too (its pixels, and a renderer's margin), so a window costs its own pixels.
  PixelWindow window;
  /// Overrides a Gaussian scene's render.gaussian_filter when not empty: the Gaussian filters
  /// are a registry of their own (splat/gaussians/gaussian_filter.hpp), whose `ewa` is not the
  /// texture kernel `ewa`, so each has its own option and a name means one filter.
  std::string gaussian_filter_spec, gaussian_filter_where;
};

struct SceneRender {
  Image color;                   ///< shaded, over the background; alpha = coverage
  std::vector<float> depth;      ///< camera depth d per pixel; +inf where nothing is seen
  std::vector<Vec3f> normal;     ///< world-space shading normal; 0 where nothing is seen
  std::vector<float> weight;     ///< forward only: sum w (leakage = 1 - weight)
  std::vector<uint32_t> count;   ///< forward only: splats per pixel
  std::vector<uint8_t> landed;   ///< forward only: 1 where a splat contributed (count > 0)
  std::vector<uint8_t> guarded;  ///< forward only: 1 where |sum w| was too small to divide
  nlohmann::json stats;
};

/// The render's planes, each `width` pixels wide, cut to `w` (in their coordinates): a renderer
/// that held a margin around its window keeps the window's pixels.
inline void crop_planes(SceneRender& r, const PixelWindow& w, int width) {
  r.color = r.color.cropped(w);
  r.depth = cropped(r.depth, w, width);
  r.normal = cropped(r.normal, w, width);
  r.weight = cropped(r.weight, w, width);
  r.count = cropped(r.count, w, width);
  r.landed = cropped(r.landed, w, width);
  r.guarded = cropped(r.guarded, w, width);
}

}  // namespace splat
