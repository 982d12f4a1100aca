#include "splat/render/render_scene.hpp"

#include "splat/backward/scene_backward.hpp"
#include "splat/forward/scene_forward.hpp"
#include "splat/gaussians/render_gaussians.hpp"

namespace splat {

SceneRender render_scene(const Scene& scene, Mapping mapping, const SceneRenderOptions& options) {
  if (!options.window.empty())
    require_window_inside(options.window, scene.camera.width, scene.camera.height, "window");
  // Gaussians are splatted by their own image formation, whatever the mapping.
  SceneRender r = scene.has_gaussians()         ? render_gaussians(scene, options)
                  : mapping == Mapping::forward ? render_scene_forward(scene, options)
                                                : render_scene_backward(scene, options);
  // Each renderer gives the window's pixels alone (docs/cluster.md): its stats say where they lie.
  if (!options.window.empty()) {
    const PixelWindow& w = options.window;
    r.stats["window"] = {w.x0, w.y0, w.x1, w.y1};
    r.stats["image_size"] = {scene.camera.width, scene.camera.height};
    r.stats["size"] = {w.width(), w.height()};
  }
  return r;
}

}  // namespace splat
