#pragma once
/// Renders a scene by backward mapping (docs/design.md, "Backward mapping"): rasterize every
/// object into one G-buffer, filter each object's texture through its faces' homographies with
/// the chosen filter, shade per pixel, composite over the background.

#include "splat/scene/scene.hpp"
#include "splat/scene/scene_render.hpp"

namespace splat {

SceneRender render_scene_backward(const Scene& scene, const SceneRenderOptions& options);

}  // namespace splat
