#pragma once
/// The models read whole, as parts with their own materials (model_part.hpp): glTF 2.0 through
/// tinygltf, and every format that splat's own readers (OBJ, PLY, OFF, STL, OM, XYZ, .splat) do
/// not take, through Assimp. docs/models.md says which reader takes which extension and why.

#include <string>
#include <vector>

#include "mesh/data/model_part.hpp"

namespace splat {

/// The extensions splat's own readers take (".obj"), besides glTF's.
bool is_own_reader_extension(const std::string& extension);

/// glTF, or an extension Assimp reads that no own reader takes.
bool is_part_model(const std::string& path);

/// The file's parts, each with its material's texture; an InputError names the file and the part.
std::vector<ModelPart> load_model_parts(const std::string& path);

/// Its perspective cameras (glTF camera nodes in node order; Assimp's in the file's order).
size_t model_camera_count(const std::string& path);
ModelCamera load_model_camera(const std::string& path, int index);

/// What the render of the file leaves out, to say once (an Assimp model's animations, bones).
std::vector<std::string> model_notes(const std::string& path);

}  // namespace splat
