#include "splat/render/render_scene.hpp"

#include "splat/backward/scene_backward.hpp"
#include "splat/forward/scene_forward.hpp"
#include "splat/gaussians/render_gaussians.hpp"
#include "splat/render/crop_window.hpp"

namespace splat {

SceneRender render_scene(const Scene& scene, Mapping mapping, const SceneRenderOptions& options) {
  if (!options.window.empty())
    require_window_inside(options.window, scene.camera.width, scene.camera.height, "window");
  // Gaussians are splatted by their own image formation, whatever the mapping.
  SceneRender r = scene.has_gaussians()         ? render_gaussians(scene, options)
                  : mapping == Mapping::forward ? render_scene_forward(scene, options)
                                                : render_scene_backward(scene, options);
  if (!options.window.empty()) crop_to_window(r, options.window, scene.camera.width, scene.camera.height);
  return r;
}

}  // namespace splat
