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

/// The planes a render must keep for these AOVs (parse_aovs' names): depth, normal, count.
RenderPlanes planes_for_aovs(const std::vector<std::string>& aovs);

/// An AOV's channels as an EXR stores them: depth Z; normal N.X N.Y N.Z; weight, leakage,
/// count, guarded their own names; alpha none (it is the image's own A).
std::vector<std::string> aov_channel_names(const std::string& aov);

/// The float channels of the AOVs `aovs` (aov_channel_names): Z, N.X N.Y N.Z, weight, leakage
/// (1 - weight), count, guarded.
std::vector<NamedChannel> aov_channels(const SceneRender& render, const std::vector<std::string>& aovs);

/// Where a render file's channel lives among a render's arrays by name (Python's dict, a tile
/// of render_tiled): R, G, B are "color" components 0 to 2, A is "alpha", an AOV's channels are
/// its own array, components in aov_channel_names' order (-1: the AOV is one plane). The
/// inverse of the names above, made from them.
struct AovPlace {
  std::string array;
  int component = -1;
};
AovPlace aov_place(const std::string& channel);

/// Writes `aov` of `render` to `path` (PNG) in false color; linear values, stored as they are.
void write_false_color(const std::string& path, const SceneRender& render, const std::string& aov);

}  // namespace splat
