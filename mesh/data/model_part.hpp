#pragma once
/// What the readers of whole models (glTF through tinygltf, the other formats through Assimp)
/// give: parts, each a triangle mesh in world space with its material's texture, and cameras.

#include <string>

#include "core/image/image.hpp"
#include "core/texture/texture.hpp"
#include "mesh/data/triangle_mesh.hpp"

namespace splat {

struct ModelPart {
  TriangleMesh mesh;                  ///< world space; UVs v up, as everywhere in splat
  Image base_color;                   ///< linear RGBA; a 64 x 64 constant where the material has no texture
  Addressing address{Address::wrap};  ///< the texture's wrap mode along u, v
  std::string where;                  ///< "x.gltf: mesh 0, primitive 1"
  MeshReport report;
};

/// A model's perspective camera, as splat's look-at pinhole: its world position, a point it
/// looks at, its up, the vertical field of view and near plane, and the aspect ratio it asks for
/// (0: none).
struct ModelCamera {
  Vec3 eye, target, up;
  double fov_y_deg = 40, near = 0.01, aspect = 0;
};

}  // namespace splat
