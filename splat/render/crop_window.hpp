#pragma once
/// Crop windows (PixelWindow, core/geometry/pixel_window.hpp): `render --window x0,y0,x1,y1`, Python's
/// `window=`, and the tiles of splat.distributed.render_tiled. The renderers compute the window's
/// pixels as a render of the whole image does; this cuts a render's planes down to it.

#include "core/geometry/pixel_window.hpp"
#include "splat/scene/scene_render.hpp"

namespace splat {

/// The render's planes (each of the whole image's width x height) cut to the window, and its
/// stats told the window ("window", "size").
void crop_to_window(SceneRender& render, const PixelWindow& window, int width, int height);

}  // namespace splat
