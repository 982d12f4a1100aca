#pragma once
/// Renders a scene by forward mapping (docs/forward.md): texels to surface samples, projected and
/// splatted with their Jacobian-scaled kernels, normalized per pixel, shaded.

#include "splat/scene/scene.hpp"
#include "splat/scene/scene_render.hpp"

namespace splat {

SceneRender render_scene_forward(const Scene& scene, const SceneRenderOptions& options);

}  // namespace splat
