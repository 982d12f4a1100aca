#pragma once
/// Assimp (Debian's libassimp, 5.2), opened on demand: libassimp.so is 10 MB, so only the module
/// splat_assimp.so links it, loaded (core/base/plugin.hpp) the first time a model of a format
/// that splat's own readers leave to Assimp is read. The interface is plain data compiled into
/// both sides; the module links none of splat's libraries, so its failures come back as messages.

#include <cstdint>
#include <string>
#include <vector>

namespace splat::assimp {

/// One mesh of the file, in world space (its nodes' transforms applied), once for every node that
/// instances it: its triangles, and its polygons of more corners as the file has them, for splat's
/// own triangulation (mesh/shape/triangulate.hpp): Assimp 5.2's cuts a concave polygon into
/// triangles that reach out of it.
struct ImportedMesh {
  std::string where;                      ///< "node 'Body', mesh 2 'Body-mesh'"
  std::vector<float> positions;           ///< x y z per vertex
  std::vector<float> normals;             ///< x y z per vertex; empty where the file has none
  std::vector<float> uvs;                 ///< u v per vertex (v up), the material's texture's channel
  std::vector<float> colors;              ///< r g b a per vertex, colour set 0; empty where none
  std::vector<uint32_t> triangles;        ///< three vertex indices a face
  std::vector<uint32_t> polygon_sizes;    ///< the corners of each face of four or more
  std::vector<uint32_t> polygon_corners;  ///< their vertex indices, polygon after polygon
  int material = 0;
};

struct ImportedMaterial {
  std::string name;
  float diffuse[4] = {1, 1, 1, 1};  ///< the diffuse colour (or PBR base colour), as written
  std::string texture;              ///< the diffuse (or base colour) texture, as written; "*N" embedded
  int wrap_u = 0, wrap_v = 0;       ///< aiTextureMapMode: 0 wrap, 1 clamp, 2 decal, 3 mirror
};

/// An embedded texture, decoded: RGBA, 8 bits a channel, rows from the top.
struct ImportedTexture {
  std::string name;  ///< its file name inside the model, where it has one
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;
};

/// A perspective camera in world space.
struct ImportedCamera {
  std::string name;
  float eye[3], target[3], up[3];
  float fov_x_deg = 0;  ///< the whole horizontal field of view
  float aspect = 0;     ///< width / height; 0: none given
  float near = 0.1f;
};

struct ImportedScene {
  std::string format;  ///< Assimp's importer, "Collada Importer"
  std::vector<ImportedMesh> meshes;
  std::vector<ImportedMaterial> materials;
  std::vector<ImportedTexture> textures;
  std::vector<ImportedCamera> cameras;
  int animations = 0, bones = 0, morph_targets = 0;  ///< rendered in the bind pose
  int skipped_primitives = 0;                        ///< meshes of points or lines only
};

class Module {
 public:
  virtual ~Module() = default;
  /// Reads the file, with identical vertices joined by Assimp's own step; false with Assimp's
  /// reason (one line) if it cannot. Stops at `max_faces` faces (a polygon of n corners counts as
  /// its n - 2 triangles).
  virtual bool read(const std::string& path, long max_faces, ImportedScene& out, std::string& error) = 0;
  /// Whether some importer of Assimp's takes this extension (".dae", lower case).
  virtual bool reads_extension(const std::string& extension) = 0;
  /// Every extension Assimp reads, "*.3ds;*.dae;..." as Assimp lists them.
  virtual std::string extensions() = 0;
};

/// The module, loaded on first use; `why` names what needs it, for the error when it is missing.
Module& module(const std::string& why);

}  // namespace splat::assimp
