#pragma once
/// glTF 2.0 files (`.gltf` with external or embedded buffers, `.glb`) through tinygltf: the
/// triangle primitives of the default scene's node hierarchy, each in world space with its
/// TEXCOORD_0 (KHR_texture_transform applied) and its material's base colour
/// (baseColorTexture times baseColorFactor, or the factor alone) and sampler wrap mode.

#include <string>
#include <vector>

#include "core/image/image.hpp"
#include "core/texture/texture.hpp"
#include "mesh/triangle_mesh.hpp"

namespace splat {

struct GltfPart {
  TriangleMesh mesh;                  ///< world space; UVs v up, as everywhere in splat
  Image base_color;                   ///< linear RGBA; a 64 x 64 constant where the material has no texture
  Addressing address{Address::wrap};  ///< the sampler's wrapS, wrapT
  std::string where;                  ///< "x.gltf: mesh 0, primitive 1"
  MeshReport report;
};

/// Every triangle primitive of the file. Bad files (a missing buffer, indices out of range, an
/// accessor of the wrong type or past its buffer, non-finite values, nodes that contain
/// themselves, modes other than triangles) are InputErrors naming the file and the part.
std::vector<GltfPart> load_gltf(const std::string& path);

/// A perspective camera of the file, as splat's look-at pinhole: its node's world position, the
/// point one unit down its -z, its +y, the vertical field of view and near plane, and the aspect
/// ratio it asks for (0: none).
struct GltfCamera {
  Vec3 eye, target, up;
  double fov_y_deg = 40, near = 0.01, aspect = 0;
};

/// The camera nodes of the default scene, in node order (depth first from its roots).
size_t gltf_camera_count(const std::string& path);
/// Camera node `index` of that order; an orthographic camera, or an index past them, is an
/// InputError naming the file and the camera.
GltfCamera load_gltf_camera(const std::string& path, int index);

/// Whether the file name is a glTF file's (.gltf, .glb).
bool is_gltf_file(const std::string& path);

}  // namespace splat
