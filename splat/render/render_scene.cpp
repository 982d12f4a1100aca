#include "splat/render/render_scene.hpp"

#include "splat/backward/scene_backward.hpp"
#include "splat/forward/scene_forward.hpp"

namespace splat {

SceneRender render_scene(const Scene& scene, Mapping mapping, const SceneRenderOptions& options) {
  return mapping == Mapping::forward ? render_scene_forward(scene, options)
                                     : render_scene_backward(scene, options);
}

}  // namespace splat
