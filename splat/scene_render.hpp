#pragma once
/// Renders a scene by backward mapping (DESIGN section 4): rasterize every object into one
/// G-buffer, filter each object's texture through its faces' homographies with the chosen
/// filter, shade per pixel, composite over the background.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "image.hpp"
#include "scene.hpp"

namespace splat {

struct SceneRenderOptions {
  std::string filter_spec;   ///< overrides the scene's render.filter when not empty
  std::string filter_where;  ///< where the spec came from
  int threads = 0;
  bool quiet = false;
};

struct SceneRender {
  Image color;                   ///< shaded, over the background; alpha = coverage
  std::vector<float> depth;      ///< camera depth d per pixel; +inf where nothing is seen
  std::vector<Vec3f> normal;     ///< world-space shading normal; 0 where nothing is seen
  std::vector<float> weight;     ///< forward only: sum w (leakage = 1 - weight)
  std::vector<uint32_t> count;   ///< forward only: splats per pixel
  std::vector<uint8_t> guarded;  ///< forward only: 1 where |sum w| was too small to divide
  nlohmann::json stats;
};

SceneRender render_scene_backward(const Scene& scene, const SceneRenderOptions& options);

/// Forward mapping (DESIGN section 5): texels to surface samples, projected and splatted.
SceneRender render_scene_forward(const Scene& scene, const SceneRenderOptions& options);

}  // namespace splat
