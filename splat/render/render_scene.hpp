#pragma once
/// One entry to both renderers: a scene rendered by the mapping asked for.

#include "core/base/mapping.hpp"
#include "splat/scene/scene.hpp"
#include "splat/scene/scene_render.hpp"

namespace splat {

SceneRender render_scene(const Scene& scene, Mapping mapping, const SceneRenderOptions& options);

/// By the scene's own `render.mapping`.
inline SceneRender render_scene(const Scene& scene, const SceneRenderOptions& options) {
  return render_scene(scene, scene.render.mapping, options);
}

}  // namespace splat
