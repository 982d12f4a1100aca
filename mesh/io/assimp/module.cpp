// splat_assimp.so: Assimp's importers behind assimp::Module. Loaded by mesh/io/assimp_module.cpp;
// links Assimp (and stb_image, for embedded textures) and none of splat's libraries.
#include <assimp/importerdesc.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <stb/stb_image.h>
#include <assimp/Importer.hpp>

#include <cmath>
#include <functional>
#include <memory>

#include "mesh/io/assimp_module.hpp"

namespace splat::assimp {

namespace {

// Assimp's messages can run over lines (a parser's context): the first, trimmed.
std::string first_line(std::string s) {
  s = s.substr(0, s.find('\n'));
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '.')) s.pop_back();
  return s.empty() ? "Assimp gave no reason" : s;
}

aiMatrix4x4 world_of(const aiNode* node) {
  aiMatrix4x4 m;
  for (; node; node = node->mParent) m = node->mTransformation * m;
  return m;
}

void add_mesh(const aiScene& scene, const aiMesh& mesh, unsigned index, const aiNode& node,
              const aiMatrix4x4& world, ImportedScene& out) {
  ImportedMesh m;
  m.where = "node '" + std::string(node.mName.C_Str()) + "', mesh " + std::to_string(index) +
            (mesh.mName.length ? " '" + std::string(mesh.mName.C_Str()) + "'" : "");
  m.material = static_cast<int>(mesh.mMaterialIndex);
  // The channel the material's diffuse texture reads (most files: 0).
  int channel = 0;
  if (mesh.mMaterialIndex < scene.mNumMaterials) {
    const aiMaterial& material = *scene.mMaterials[mesh.mMaterialIndex];
    const aiTextureType type =
        material.GetTextureCount(aiTextureType_DIFFUSE) ? aiTextureType_DIFFUSE : aiTextureType_BASE_COLOR;
    int source = 0;
    if (material.Get(AI_MATKEY_UVWSRC(type, 0), source) == aiReturn_SUCCESS && source >= 0 &&
        source < AI_MAX_NUMBER_OF_TEXTURECOORDS && mesh.HasTextureCoords(source))
      channel = source;
  }
  aiMatrix3x3 normal_matrix(world);
  normal_matrix.Inverse().Transpose();
  for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
    const aiVector3D p = world * mesh.mVertices[v];
    m.positions.insert(m.positions.end(), {p.x, p.y, p.z});
    if (mesh.HasNormals()) {
      const aiVector3D n = normal_matrix * mesh.mNormals[v];
      m.normals.insert(m.normals.end(), {n.x, n.y, n.z});
    }
    if (mesh.HasTextureCoords(channel))
      m.uvs.insert(m.uvs.end(), {mesh.mTextureCoords[channel][v].x, mesh.mTextureCoords[channel][v].y});
    if (mesh.HasVertexColors(0)) {
      const aiColor4D& c = mesh.mColors[0][v];
      m.colors.insert(m.colors.end(), {c.r, c.g, c.b, c.a});
    }
  }
  for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
    const aiFace& face = mesh.mFaces[f];
    if (face.mNumIndices == 3) {
      m.triangles.insert(m.triangles.end(), {face.mIndices[0], face.mIndices[1], face.mIndices[2]});
    } else if (face.mNumIndices > 3) {
      m.polygon_sizes.push_back(face.mNumIndices);
      m.polygon_corners.insert(m.polygon_corners.end(), face.mIndices, face.mIndices + face.mNumIndices);
    }  // else a point or line left in a mixed mesh
  }
  out.bones += static_cast<int>(mesh.mNumBones);
  out.morph_targets += static_cast<int>(mesh.mNumAnimMeshes);
  out.meshes.push_back(std::move(m));
}

ImportedMaterial material_of(const aiScene& scene, const aiMaterial& material) {
  ImportedMaterial out;
  aiString name;
  if (material.Get(AI_MATKEY_NAME, name) == aiReturn_SUCCESS) out.name = name.C_Str();
  // A PBR file (glTF, FBX's Stingray, USD) gives a base colour; the others a diffuse one.
  const bool pbr = material.GetTextureCount(aiTextureType_DIFFUSE) == 0 &&
                   material.GetTextureCount(aiTextureType_BASE_COLOR) > 0;
  aiColor4D c(1, 1, 1, 1);
  if ((pbr && material.Get(AI_MATKEY_BASE_COLOR, c) == aiReturn_SUCCESS) ||
      material.Get(AI_MATKEY_COLOR_DIFFUSE, c) == aiReturn_SUCCESS ||
      material.Get(AI_MATKEY_BASE_COLOR, c) == aiReturn_SUCCESS)
    out.diffuse[0] = c.r, out.diffuse[1] = c.g, out.diffuse[2] = c.b, out.diffuse[3] = c.a;
  const aiTextureType type = pbr ? aiTextureType_BASE_COLOR : aiTextureType_DIFFUSE;
  aiString file;
  aiTextureMapMode mode[2] = {aiTextureMapMode_Wrap, aiTextureMapMode_Wrap};
  if (material.GetTexture(type, 0, &file, nullptr, nullptr, nullptr, nullptr, mode) == aiReturn_SUCCESS) {
    out.texture = file.C_Str();
    // An embedded texture named by its file name (FBX, 3MF): by its index, as "*N" names it.
    if (!out.texture.empty() && out.texture[0] != '*')
      for (unsigned t = 0; t < scene.mNumTextures; ++t)
        if (scene.mTextures[t] == scene.GetEmbeddedTexture(file.C_Str()))
          out.texture = "*" + std::to_string(t);
    out.wrap_u = mode[0], out.wrap_v = mode[1];
  }
  return out;
}

bool decode(const aiTexture& t, ImportedTexture& out, std::string& error) {
  out.name = t.mFilename.C_Str();
  if (t.mHeight == 0) {  // the bytes of an image file, mWidth of them
    int n = 0;
    std::unique_ptr<stbi_uc, void (*)(void*)> pixels(
        stbi_load_from_memory(reinterpret_cast<const stbi_uc*>(t.pcData), static_cast<int>(t.mWidth),
                              &out.width, &out.height, &n, 4),
        stbi_image_free);
    if (!pixels) {
      error = std::string("its embedded texture '") + out.name + "' (" + t.achFormatHint +
              ") could not be decoded: " + stbi_failure_reason();
      return false;
    }
    out.rgba.assign(pixels.get(), pixels.get() + static_cast<size_t>(out.width) * out.height * 4);
    return true;
  }
  out.width = static_cast<int>(t.mWidth), out.height = static_cast<int>(t.mHeight);
  out.rgba.resize(static_cast<size_t>(out.width) * out.height * 4);
  for (size_t i = 0; i < static_cast<size_t>(out.width) * out.height; ++i) {
    const aiTexel& x = t.pcData[i];
    out.rgba[4 * i] = x.r, out.rgba[4 * i + 1] = x.g, out.rgba[4 * i + 2] = x.b, out.rgba[4 * i + 3] = x.a;
  }
  return true;
}

void add_cameras(const aiScene& scene, ImportedScene& out) {
  for (unsigned c = 0; c < scene.mNumCameras; ++c) {
    const aiCamera& cam = *scene.mCameras[c];
    if (cam.mOrthographicWidth > 0 || !(cam.mHorizontalFOV > 0)) continue;
    const aiNode* node = scene.mRootNode->FindNode(cam.mName);
    const aiMatrix4x4 world = node ? world_of(node) : aiMatrix4x4();
    const aiVector3D eye = world * cam.mPosition, target = world * (cam.mPosition + cam.mLookAt),
                     up = aiMatrix3x3(world) * cam.mUp;
    ImportedCamera k;
    k.name = cam.mName.C_Str();
    k.eye[0] = eye.x, k.eye[1] = eye.y, k.eye[2] = eye.z;
    k.target[0] = target.x, k.target[1] = target.y, k.target[2] = target.z;
    k.up[0] = up.x, k.up[1] = up.y, k.up[2] = up.z;
    // aiCamera's documentation calls mHorizontalFOV half the angle, but Assimp 5.2's importers
    // (COLLADA's xfov, FBX's FieldOfView, 3DS's lens) all store the whole angle there.
    k.fov_x_deg = static_cast<float>(cam.mHorizontalFOV * 180 / M_PI);
    k.aspect = cam.mAspect;
    k.near = cam.mClipPlaneNear;
    out.cameras.push_back(k);
  }
}

class AssimpModule : public Module {
 public:
  bool read(const std::string& path, long max_faces, ImportedScene& out, std::string& error) override {
    Assimp::Importer importer;
    // Points and lines are dropped: a surface renderer has nothing to map a texture onto.
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    // No aiProcess_Triangulate: polygons come back whole, for splat's triangulation (the host's).
    const unsigned steps = aiProcess_JoinIdenticalVertices | aiProcess_SortByPType | aiProcess_GenUVCoords |
                           aiProcess_TransformUVCoords | aiProcess_ValidateDataStructure;
    const aiScene* scene = importer.ReadFile(path, steps);
    if (!scene) {
      error = first_line(importer.GetErrorString());
      return false;
    }
    const std::string ext =
        path.substr(path.find_last_of('.') == std::string::npos ? path.size() : path.find_last_of('.'));
    if (const aiImporterDesc* d =
            importer.GetImporterInfo(static_cast<size_t>(importer.GetImporterIndex(ext.c_str()))))
      out.format = d->mName;
    out.animations = static_cast<int>(scene->mNumAnimations);
    for (unsigned m = 0; m < scene->mNumMaterials; ++m)
      out.materials.push_back(material_of(*scene, *scene->mMaterials[m]));
    for (unsigned t = 0; t < scene->mNumTextures; ++t) {
      ImportedTexture texture;
      if (!decode(*scene->mTextures[t], texture, error)) return false;
      out.textures.push_back(std::move(texture));
    }
    long faces = 0;
    bool over = false;
    std::function<void(const aiNode&, const aiMatrix4x4&, int)> walk =
        [&](const aiNode& node, const aiMatrix4x4& parent, int depth) {
          const aiMatrix4x4 world = parent * node.mTransformation;
          for (unsigned i = 0; i < node.mNumMeshes && !over; ++i) {
            const unsigned index = node.mMeshes[i];
            if (index >= scene->mNumMeshes) continue;
            const aiMesh& mesh = *scene->mMeshes[index];
            if (!(mesh.mPrimitiveTypes & (aiPrimitiveType_TRIANGLE | aiPrimitiveType_POLYGON))) {
              ++out.skipped_primitives;
              continue;
            }
            for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
              const unsigned corners = mesh.mFaces[f].mNumIndices;
              faces += corners >= 3 ? corners - 2 : 0;  // the triangles it makes
            }
            if (faces > max_faces) {
              over = true;
              return;
            }
            add_mesh(*scene, mesh, index, node, world, out);
          }
          if (depth < 1000)
            for (unsigned c = 0; c < node.mNumChildren && !over; ++c)
              walk(*node.mChildren[c], world, depth + 1);
        };
    if (scene->mRootNode) walk(*scene->mRootNode, aiMatrix4x4(), 0);
    if (over) {
      error = "more than " + std::to_string(max_faces) + " faces";
      return false;
    }
    if (scene->mRootNode) add_cameras(*scene, out);
    return true;
  }

  bool reads_extension(const std::string& extension) override {
    return Assimp::Importer().IsExtensionSupported(extension);
  }

  std::string extensions() override {
    std::string s;
    Assimp::Importer().GetExtensionList(s);
    return s;
  }
};

}  // namespace

}  // namespace splat::assimp

// A splat::assimp::Module* (core/base/plugin.hpp's entries all return void*).
extern "C" __attribute__((visibility("default"))) void* splat_assimp_module() {
  static splat::assimp::AssimpModule module;
  return static_cast<splat::assimp::Module*>(&module);
}
