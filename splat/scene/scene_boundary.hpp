#pragma once
/// The distance of each pixel to the nearest boundary pixel (core/measure/boundary.hpp), from what marks
/// the boundaries of a view: a scene's coverage and depth edges, or an image's alpha. The band
/// of `compare` and the studies, shared by the tool and the Python module.

#include <string>
#include <vector>

#include "core/image/image.hpp"
#include "splat/scene/scene.hpp"

namespace splat {

/// From a depth pass's depths (covered where finite: +inf where nothing is seen).
std::vector<float> depth_boundary_distance(const std::vector<float>& depth, int w, int h);

/// From the scene's depth pass; an InputError names `where` when its camera is not w x h.
std::vector<float> scene_boundary_distance(const Scene& scene, int w, int h, const std::string& where);

/// From the coverage edges of `image`'s alpha (covered where alpha > 1/2).
std::vector<float> alpha_boundary_distance(const Image& image);

}  // namespace splat
