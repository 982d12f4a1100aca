#pragma once
/// glTF 2.0 files (`.gltf` with external or embedded buffers, `.glb`) through tinygltf: the
/// triangle primitives of the default scene's node hierarchy, each in world space with its
/// TEXCOORD_0 (KHR_texture_transform applied) and its material's base colour
/// (baseColorTexture times baseColorFactor, or the factor alone) and sampler wrap mode.

#include <string>
#include <vector>

#include "mesh/data/model_part.hpp"

namespace splat {

/// Every triangle primitive of the file. Bad files (a missing buffer, indices out of range, an
/// accessor of the wrong type or past its buffer, non-finite values, nodes that contain
/// themselves, modes other than triangles) are InputErrors naming the file and the part.
std::vector<ModelPart> load_gltf(const std::string& path);

/// The camera nodes of the default scene, in node order (depth first from its roots).
size_t gltf_camera_count(const std::string& path);
/// Camera node `index` of that order (its node's world position, the point one unit down its -z,
/// its +y); an orthographic camera, or an index past them, is an
/// InputError naming the file and the camera.
ModelCamera load_gltf_camera(const std::string& path, int index);

/// Whether the file name is a glTF file's (.gltf, .glb).
bool is_gltf_file(const std::string& path);

}  // namespace splat
