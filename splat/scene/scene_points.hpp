#pragma once
/// Surfels sampled from a scene object's mesh (`splat points`, docs/points.md): one at each position
/// of a vertex a face uses (a seam's or a pole's copies are one), at its world position, with the
/// area-weighted normal of its faces, a radius from the spacing (estimate_radii), and its texture's color
/// prefiltered over the disc: `jsinc` at the vertex's UV with an isotropic footprint of the disc's diameter
/// in texels, so a cloud of a finely textured mesh carries the texture's mean over each disc, not one texel's
/// aliased value.

#include "mesh/data/point_cloud.hpp"
#include "splat/scene/scene_objects.hpp"

namespace splat {

PointCloud surfels_from_object(const SceneObject& object);

}  // namespace splat
