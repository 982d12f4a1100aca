#pragma once
/// AOVs as pictures: each map of a render (depth, normal, alpha, weight, leakage, count,
/// guarded) in false color, with its value range in the file's metadata ("splat:range").

#include <string>
#include <vector>

#include "core/image/image_io.hpp"
#include "splat/scene/scene_render.hpp"

namespace splat {

/// The AOVs of a comma-separated list checked: depth, normal, alpha; forward also weight,
/// leakage, count, guarded. A UsageError names `where` (the CLI's --aov, Python's aovs).
std::vector<std::string> parse_aovs(const std::vector<std::string>& names, bool forward,
                                    const std::string& where);

/// The float channels of the AOVs `aovs` (alpha excepted: it is the image's own A), named as an
/// EXR stores them: Z, N.X N.Y N.Z, weight, leakage (1 - weight), count, guarded.
/// The planes a render must keep for these AOVs (parse_aovs' names): depth, normal, count.
RenderPlanes planes_for_aovs(const std::vector<std::string>& aovs);

std::vector<NamedChannel> aov_channels(const SceneRender& render, const std::vector<std::string>& aovs);

/// Writes `aov` of `render` to `path` (PNG) in false color; linear values, stored as they are.
void write_false_color(const std::string& path, const SceneRender& render, const std::string& aov);

}  // namespace splat
