#pragma once
/// The model formats splat's own readers leave to Assimp (COLLADA, FBX, 3DS, Blender, LightWave,
/// DirectX .x, ASE, AC3D, AMF, 3MF and some 30 more; docs/models.md has the table): each file's
/// triangles in world space, grouped by material into parts with the material's diffuse texture
/// (external, or embedded in the file) or colour, vertex colours, and its perspective cameras.

#include <memory>
#include <string>
#include <vector>

#include "mesh/data/model_part.hpp"

namespace splat {

struct AssimpModel {
  std::string format;            ///< Assimp's importer, "Collada Importer"
  std::vector<ModelPart> parts;  ///< one a material in use, in material order
  std::vector<ModelCamera> cameras;
  std::vector<std::string> notes;  ///< what the render leaves out: animations, bones, lines
};

/// Whether Assimp reads files of this name's extension. Loads the module the first time it is
/// asked (the callers ask only for extensions splat's own readers do not take).
bool assimp_reads(const std::string& path);

/// Every extension Assimp reads, lower case and without dots, sorted.
std::vector<std::string> assimp_extensions();

/// The file through Assimp (in a child process, assimp_child.hpp). Its reason in one line (an
/// InputError naming the file) where Assimp cannot read it, or where it holds no triangles or
/// more faces than the budget. Texture files are found against the model's folder (Windows
/// separators read as `/`, Blender's `//` as the model's folder, a name of another case, the
/// file beside the model where the written folder is not there); a material whose texture is
/// not found renders its colour, with a warning. Kept for the next call with the same file,
/// size and modification time.
std::shared_ptr<const AssimpModel> load_assimp(const std::string& path);

}  // namespace splat
