#pragma once
/// AOVs as pictures: each map of a render (depth, normal, alpha, weight, leakage, count,
/// guarded) in false color, with its value range in the file's metadata ("splat:range").

#include <string>

#include "splat/scene/scene_render.hpp"

namespace splat {

/// Writes `aov` of `render` to `path` (PNG) in false color; linear values, stored as they are.
void write_false_color(const std::string& path, const SceneRender& render, const std::string& aov);

}  // namespace splat
