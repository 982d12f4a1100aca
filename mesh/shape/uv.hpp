#pragma once
/// UV generators (docs/design.md section 9, `uv.source`), written per corner. `planar` projects along an
/// axis onto the mesh's bounding box; `spherical` and `cylindrical` take the angle around +y
/// about the bounding box's center. A triangle that straddles the angle's wrap-around gets its
/// small-u corners moved up by 1, so its UVs stay consistent (with `wrap` addressing the texture
/// continues) instead of running backwards across the whole texture; a corner on the axis (a
/// pole) takes the mean u of the other two. Then uv = uv * scale + offset.

#include <string>

#include "mesh/data/triangle_mesh.hpp"

namespace splat {

enum class UvSource { file, planar, spherical, cylindrical };

struct UvSpec {
  UvSource source = UvSource::file;
  int axis = 1;  ///< planar: 0 x, 1 y, 2 z
  Vec2 scale{1, 1}, offset{0, 0};
};

/// Writes mesh.uvs (replacing any). `file` keeps the mesh's own and only scales and offsets them.
void generate_uvs(TriangleMesh& mesh, const UvSpec& spec);

}  // namespace splat
