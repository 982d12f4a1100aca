#pragma once
/// Procedural shapes with their own UVs and analytic normals, centered at the origin:
///   plane     in the x-z plane, normal +y, `size` [x, z] (default [2, 2]), u along +x and v along
///             +z over [0, 1]
///   sphere    `radius` 1; u around +y (longitude), v from the south pole (0) to the north (1)
///   torus     radii `major` 1 and `minor` 0.35 around +y; u around the axis, v around the tube
///   cylinder  `radius` 1, `height` 2 along y, open; u around, v up
///   cube      `size` 2; each face its own [0, 1] square
/// `segments` sets the tessellation. A registry, like filters and textures.

#include <memory>

#include "core/base/registry.hpp"
#include "mesh/data/triangle_mesh.hpp"

namespace splat {

const Registry<TriangleMesh>& shape_registry();

}  // namespace splat
