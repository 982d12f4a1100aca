#include "mesh/io/gltf.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

#include <fmt/format.h>
#include <tiny_gltf.h>
#include <nlohmann/json.hpp>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/base/input_files.hpp"
#include "core/image/color.hpp"

namespace splat {

namespace {

using Matrix4 = Eigen::Matrix4d;

size_t component_size(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

// One accessor's values as doubles, `components` of them per element, checked: its view and
// buffer exist and hold it, its type is `components` wide, its component type one of `allowed`,
// and every value finite. Normalized integers are scaled to [0, 1].
std::vector<double> read_accessor(const tinygltf::Model& model, int index, int components,
                                  const std::vector<int>& allowed, const std::string& where) {
  if (index < 0 || index >= static_cast<int>(model.accessors.size()))
    input_error(where, "accessor {} does not exist", index);
  const tinygltf::Accessor& a = model.accessors[index];
  const std::string at = fmt::format("{} (accessor {})", where, index);
  if (a.sparse.isSparse) input_error(at, "sparse accessors are not supported");
  if (tinygltf::GetNumComponentsInType(a.type) != components)
    input_error(at, "has {} components a value, {} expected", tinygltf::GetNumComponentsInType(a.type),
                components);
  if (std::find(allowed.begin(), allowed.end(), a.componentType) == allowed.end())
    input_error(at, "component type {} is not allowed here", a.componentType);
  if (a.bufferView < 0 || a.bufferView >= static_cast<int>(model.bufferViews.size()))
    input_error(at, "buffer view {} does not exist", a.bufferView);
  const tinygltf::BufferView& v = model.bufferViews[a.bufferView];
  if (v.buffer < 0 || v.buffer >= static_cast<int>(model.buffers.size()))
    input_error(at, "buffer {} does not exist", v.buffer);
  const std::vector<unsigned char>& data = model.buffers[v.buffer].data;
  const size_t size = component_size(a.componentType), element = size * components;
  const size_t stride = v.byteStride ? v.byteStride : element;
  if (a.count == 0) return {};
  // In size_t, each bound checked before the next sum could overflow.
  const bool view_fits = v.byteOffset <= data.size() && v.byteLength <= data.size() - v.byteOffset;
  const bool span_fits =
      stride >= element && a.byteOffset <= v.byteLength &&
      a.count - 1 <=
          (v.byteLength - a.byteOffset - std::min(element, v.byteLength - a.byteOffset)) / stride &&
      element <= v.byteLength - a.byteOffset - (a.count - 1) * stride;
  if (!view_fits || !span_fits)
    input_error(at, "{} values of {} bytes reach past its buffer view or buffer", a.count, element);
  std::vector<double> out(a.count * components);
  const unsigned char* base = data.data() + v.byteOffset + a.byteOffset;
  for (size_t i = 0; i < a.count; ++i)
    for (int c = 0; c < components; ++c) {
      const unsigned char* p = base + i * stride + c * size;
      double x = 0;
      switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
          float f;
          std::memcpy(&f, p, 4);
          x = f;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
          x = *p / (a.normalized ? 255.0 : 1.0);
          break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
          uint16_t u;
          std::memcpy(&u, p, 2);
          x = u / (a.normalized ? 65535.0 : 1.0);
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
          uint32_t u;
          std::memcpy(&u, p, 4);
          x = u;
          break;
        }
        default:
          input_error(at, "component type {} is not read", a.componentType);
      }
      if (!std::isfinite(x)) input_error(at, "value {} is not finite", i);
      out[i * components + c] = x;
    }
  return out;
}

Matrix4 local_matrix(const tinygltf::Node& n, const std::string& where) {
  Matrix4 m = Matrix4::Identity();
  if (n.matrix.size() == 16) {
    for (int k = 0; k < 16; ++k) m(k % 4, k / 4) = n.matrix[k];  // column-major
  } else {
    Matrix4 t = Matrix4::Identity(), r = Matrix4::Identity(), s = Matrix4::Identity();
    if (n.translation.size() == 3)
      t.block<3, 1>(0, 3) = Vec3(n.translation[0], n.translation[1], n.translation[2]);
    if (n.rotation.size() == 4) {
      const Eigen::Quaterniond q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);  // x y z w
      r.block<3, 3>(0, 0) = q.normalized().toRotationMatrix();
    }
    if (n.scale.size() == 3) s.diagonal().head<3>() = Vec3(n.scale[0], n.scale[1], n.scale[2]);
    m = t * r * s;
  }
  if (!m.allFinite()) input_error(where, "its transform is not finite");
  return m;
}

// The base colour of a material as a linear texture: its baseColorTexture (8- or 16-bit, sRGB
// decoded) times baseColorFactor, else the factor on 64 x 64 texels; and the sampler's wrap.
Image base_color(const tinygltf::Model& model, int material, Addressing& address, Vec2(&uv_offset),
                 Mat2& uv_linear, const std::string& where) {
  Rgba factor{1, 1, 1, 1};
  uv_offset = Vec2::Zero(), uv_linear = Mat2::Identity();
  if (material < 0) return Image(64, 64, factor);
  if (material >= static_cast<int>(model.materials.size()))
    input_error(where, "material {} does not exist", material);
  const tinygltf::PbrMetallicRoughness& pbr = model.materials[material].pbrMetallicRoughness;
  if (pbr.baseColorFactor.size() == 4)
    for (int c = 0; c < 4; ++c) factor[c] = static_cast<float>(pbr.baseColorFactor[c]);
  const int t = pbr.baseColorTexture.index;
  if (t < 0) return Image(64, 64, factor);
  if (pbr.baseColorTexture.texCoord != 0)
    input_error(where, "the base colour reads TEXCOORD_{}: only TEXCOORD_0 is read",
                pbr.baseColorTexture.texCoord);
  if (t >= static_cast<int>(model.textures.size())) input_error(where, "texture {} does not exist", t);
  const tinygltf::Texture& texture = model.textures[t];
  if (texture.sampler >= 0) {
    if (texture.sampler >= static_cast<int>(model.samplers.size()))
      input_error(where, "sampler {} does not exist", texture.sampler);
    const tinygltf::Sampler& s = model.samplers[texture.sampler];
    // wrapS runs along u, splat's s; wrapT along v, splat's t (v turned over, t = (1 - v) H, which
    // every one of the three modes is symmetric under).
    auto mode = [](int wrap) {
      return wrap == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE     ? Address::clamp
             : wrap == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT ? Address::mirror
                                                             : Address::wrap;
    };
    address = Addressing(mode(s.wrapS), mode(s.wrapT));
  }
  // KHR_texture_transform: uv' = offset + R(rotation) S(scale) uv, in glTF's UV space.
  auto ext = pbr.baseColorTexture.extensions.find("KHR_texture_transform");
  if (ext != pbr.baseColorTexture.extensions.end()) {
    const tinygltf::Value& x = ext->second;
    auto number = [&](const tinygltf::Value& v) { return v.IsNumber() ? v.GetNumberAsDouble() : 0.0; };
    if (x.Has("offset") && x.Get("offset").ArrayLen() == 2)
      uv_offset = Vec2(number(x.Get("offset").Get(0)), number(x.Get("offset").Get(1)));
    const double rotation = x.Has("rotation") ? number(x.Get("rotation")) : 0.0;
    Vec2 scale(1, 1);
    if (x.Has("scale") && x.Get("scale").ArrayLen() == 2)
      scale = Vec2(number(x.Get("scale").Get(0)), number(x.Get("scale").Get(1)));
    Mat2 r;
    r << std::cos(rotation), std::sin(rotation), -std::sin(rotation), std::cos(rotation);
    uv_linear = r * scale.asDiagonal();
    if (!uv_linear.allFinite() || !uv_offset.allFinite())
      input_error(where, "KHR_texture_transform is not finite");
  }
  if (texture.source < 0 || texture.source >= static_cast<int>(model.images.size()))
    input_error(where, "texture {} has no image", t);
  const tinygltf::Image& im = model.images[texture.source];
  const int n = im.component;
  const size_t bytes = im.bits == 16 ? 2 : 1;
  if (im.width <= 0 || im.height <= 0 || n < 1 || n > 4 || (im.bits != 8 && im.bits != 16) ||
      im.image.size() != static_cast<size_t>(im.width) * im.height * n * bytes)
    input_error(where, "image {} could not be decoded", texture.source);
  Image out(im.width, im.height, Image::Uninitialized{});
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      float v[4] = {0, 0, 0, 1};
      for (int c = 0; c < n; ++c) {
        const size_t i = ((static_cast<size_t>(y) * im.width + x) * n + c) * bytes;
        v[c] = bytes == 2 ? (im.image[i] | im.image[i + 1] << 8) / 65535.0f : im.image[i] / 255.0f;
      }
      if (n <= 2) v[3] = n == 2 ? v[1] : 1, v[1] = v[2] = v[0];  // gray (and alpha)
      Rgba& p = out.at(x, y);
      for (int c = 0; c < 3; ++c) p[c] = srgb_to_linear(v[c]) * factor[c];  // sRGB, as the spec says
      p[3] = v[3] * factor[3];
    }
  return out;
}

const char* mode_name(int mode) {
  switch (mode) {
    case TINYGLTF_MODE_POINTS:
      return "points";
    case TINYGLTF_MODE_LINE:
      return "lines";
    case TINYGLTF_MODE_LINE_LOOP:
      return "a line loop";
    case TINYGLTF_MODE_LINE_STRIP:
      return "a line strip";
    default:
      return "not a glTF mode";
  }
}

// A strip's or fan's indices as the triangles they stand for, in the glTF 2.0 specification's
// order (section 3.7.2.1): strip triangle i is (v_i, v_{i + 1 + i % 2}, v_{i + 2 - i % 2}), so
// every other one turns back to keep the winding; fan triangle i is (v_{i + 1}, v_{i + 2}, v_0).
// A strip's degenerate joins (a repeated index) become degenerate triangles, which the mesh's
// validation drops and counts.
std::vector<size_t> triangle_list(int mode, const std::vector<size_t>& v) {
  std::vector<size_t> out;
  for (size_t i = 0; i + 2 < v.size(); ++i) {
    if (mode == TINYGLTF_MODE_TRIANGLE_STRIP)
      out.insert(out.end(), {v[i], v[i + 1 + i % 2], v[i + 2 - i % 2]});
    else
      out.insert(out.end(), {v[i + 1], v[i + 2], v[0]});
  }
  return out;
}

struct Reader {
  const tinygltf::Model& model;
  std::string path;
  bool meshes = true;  // false: the cameras alone
  std::vector<ModelPart> parts;
  std::vector<std::pair<int, Matrix4>> cameras;  // camera index and its node's world matrix, in node order
  std::set<int> on_path;                         // the nodes between the root and the one being read

  void node(int index, const Matrix4& parent) {
    if (index < 0 || index >= static_cast<int>(model.nodes.size()))
      input_error(path, "node {} does not exist", index);
    const std::string where = fmt::format("{}: node {}", path, index);
    if (!on_path.insert(index).second) input_error(where, "contains itself (its children lead back to it)");
    const tinygltf::Node& n = model.nodes[index];
    const Matrix4 world = parent * local_matrix(n, where);
    if (meshes && n.mesh >= 0) mesh(n.mesh, world);
    if (n.camera >= 0) cameras.emplace_back(n.camera, world);
    for (int c : n.children) node(c, world);
    on_path.erase(index);
  }

  void mesh(int index, const Matrix4& world) {
    if (index >= static_cast<int>(model.meshes.size())) input_error(path, "mesh {} does not exist", index);
    const tinygltf::Mesh& m = model.meshes[index];
    const Eigen::Matrix3d normal_matrix = world.block<3, 3>(0, 0).inverse().transpose();
    for (size_t p = 0; p < m.primitives.size(); ++p) {
      const tinygltf::Primitive& prim = m.primitives[p];
      const std::string where = fmt::format("{}: mesh {}, primitive {}", path, index, p);
      const int mode = prim.mode == -1 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
      if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
          mode != TINYGLTF_MODE_TRIANGLE_FAN)
        input_error(where, "mode {} ({}) is not a surface; splat reads triangles, strips and fans (4, 5, 6)",
                    mode, mode_name(mode));
      auto attribute = [&](const char* name) {
        auto it = prim.attributes.find(name);
        return it == prim.attributes.end() ? -1 : it->second;
      };
      if (attribute("POSITION") < 0) input_error(where, "has no POSITION");
      const std::vector<double> pos =
          read_accessor(model, attribute("POSITION"), 3, {TINYGLTF_COMPONENT_TYPE_FLOAT}, where);
      const size_t count = pos.size() / 3;
      std::vector<double> uv, nrm;
      if (attribute("TEXCOORD_0") >= 0)
        uv = read_accessor(model, attribute("TEXCOORD_0"), 2,
                           {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                            TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                           where);
      if (attribute("NORMAL") >= 0)
        nrm = read_accessor(model, attribute("NORMAL"), 3, {TINYGLTF_COMPONENT_TYPE_FLOAT}, where);
      // COLOR_0: linear RGB or RGBA (its alpha is not read), float or normalized integers.
      std::vector<double> col;
      int col_width = 3;
      if (attribute("COLOR_0") >= 0) {
        const int a = attribute("COLOR_0");
        if (a < static_cast<int>(model.accessors.size()) &&
            tinygltf::GetNumComponentsInType(model.accessors[a].type) == 4)
          col_width = 4;
        col = read_accessor(model, a, col_width,
                            {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                             TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                            where);
      }
      if ((!uv.empty() && uv.size() / 2 != count) || (!nrm.empty() && nrm.size() / 3 != count) ||
          (!col.empty() && col.size() / col_width != count))
        input_error(where, "its attributes have different counts");
      std::vector<size_t> idx;
      if (prim.indices >= 0) {
        for (double i :
             read_accessor(model, prim.indices, 1,
                           {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                            TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
                           where)) {
          if (i >= static_cast<double>(count))
            input_error(where, "index {} is outside its {} vertices", i, count);
          idx.push_back(static_cast<size_t>(i));
        }
      } else {
        for (size_t i = 0; i < count; ++i) idx.push_back(i);
      }
      if (mode == TINYGLTF_MODE_TRIANGLES && idx.size() % 3 != 0)
        input_error(where, "{} indices are not whole triangles", idx.size());
      if (mode != TINYGLTF_MODE_TRIANGLES) idx = triangle_list(mode, idx);
      ModelPart part;
      part.where = where;
      Vec2 uv_offset;
      Mat2 uv_linear;
      part.base_color = base_color(model, prim.material, part.address, uv_offset, uv_linear, where);
      TriangleMesh& mesh = part.mesh;
      for (size_t v = 0; v < count; ++v) {
        const Eigen::Vector4d p = world * Eigen::Vector4d(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2], 1);
        mesh.positions.emplace_back(p.head<3>());
      }
      for (size_t t = 0; t + 2 < idx.size(); t += 3) {
        const std::array<int, 3> f = {static_cast<int>(idx[t]), static_cast<int>(idx[t + 1]),
                                      static_cast<int>(idx[t + 2])};
        mesh.faces.push_back(f);
        if (!uv.empty()) {
          std::array<Vec2, 3> c;
          for (int k = 0; k < 3; ++k) {
            const Vec2 g = uv_offset + uv_linear * Vec2(uv[2 * f[k]], uv[2 * f[k] + 1]);
            c[k] = Vec2(g.x(), 1 - g.y());  // glTF's v runs down the image; splat's up (t = (1 - v) H)
          }
          mesh.uvs.push_back(c);
        }
        if (!col.empty()) {
          std::array<Vec3, 3> c;
          for (int k = 0; k < 3; ++k)
            c[k] = Vec3(col[col_width * f[k]], col[col_width * f[k] + 1], col[col_width * f[k] + 2]);
          mesh.colors.push_back(c);
        }
        if (!nrm.empty()) {
          std::array<Vec3, 3> c;
          for (int k = 0; k < 3; ++k)
            c[k] = (normal_matrix * Vec3(nrm[3 * f[k]], nrm[3 * f[k] + 1], nrm[3 * f[k] + 2])).normalized();
          mesh.normals.push_back(c);
        }
      }
      part.report = validate(mesh);
      if (mesh.faces.empty()) input_error(where, "has no valid triangles");
      if (mesh.normals.empty() || !mesh.normals.front()[0].allFinite())
        mesh.normals.clear(), compute_normals(mesh);
      parts.push_back(std::move(part));
    }
  }
};

}  // namespace

namespace {

// glTF 1.0 (2015) keys its objects by name where 2.0 lists them: tinygltf refuses it or reads it
// as an empty 2.0 file, and either way the file is named for what it is. A .glb says its version in its
// header (1: the KHR_binary_glTF container of 1.0); a .gltf in asset.version.
void refuse_gltf1(const std::string& path, bool binary) {
  std::ifstream in(path, std::ios::binary);
  std::string version;
  if (binary) {
    char header[8] = {};
    in.read(header, 8);
    uint32_t v = 0;
    std::memcpy(&v, header + 4, 4);
    if (in && std::memcmp(header, "glTF", 4) == 0 && v == 1) version = "1";
  } else {
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_object() && j.contains("asset") && j["asset"].is_object() && j["asset"].contains("version") &&
        j["asset"]["version"].is_string())
      version = j["asset"]["version"].get<std::string>();
  }
  if (version.starts_with("1"))
    input_error(path, "glTF 1.0: splat reads glTF 2.0 (convert it, e.g. with Blender or gltf-pipeline)");
}

}  // namespace

bool is_gltf_file(const std::string& path) {
  const std::string ext = lower_extension(path);
  return ext == ".gltf" || ext == ".glb";
}

namespace {

// The buffers and images tinygltf read beside the file (URIs relative to its folder, with their
// %XX escapes), as inputs of what is made from it (core/base/input_files.hpp).
void note_external_files(const std::string& path, const tinygltf::Model& model) {
  auto note = [&](const std::string& uri) {
    if (uri.empty() || uri.starts_with("data:")) return;
    std::string decoded;
    for (size_t i = 0; i < uri.size(); ++i) {
      if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(uri[i + 1]) && std::isxdigit(uri[i + 2])) {
        decoded += static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
        i += 2;
      } else {
        decoded += uri[i];
      }
    }
    note_input_file((std::filesystem::path(path).parent_path() / decoded).string());
  };
  for (const tinygltf::Buffer& b : model.buffers) note(b.uri);
  for (const tinygltf::Image& i : model.images) note(i.uri);
}

// The file's default scene walked from its roots (every node where it has no scene).
void read_gltf(const std::string& path, tinygltf::Model& model, Reader& r) {
  require_readable_file(path);
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  const std::string ext = lower_extension(path);
  const bool ok = ext == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                                : loader.LoadASCIIFromFile(&model, &err, &warn, path);
  if (!ok) {
    refuse_gltf1(path, ext == ".glb");
    std::string first = err.substr(0, err.find('\n'));
    first.erase(first.find_last_not_of(" \r\n") + 1);
    input_error(path, "not a readable glTF file: {}", first.empty() ? "tinygltf gave no reason" : first);
  }
  note_external_files(path, model);
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    const int s = model.defaultScene >= 0 ? model.defaultScene : 0;
    if (s >= static_cast<int>(model.scenes.size())) input_error(path, "scene {} does not exist", s);
    roots = model.scenes[s].nodes;
  } else {
    for (size_t n = 0; n < model.nodes.size(); ++n) roots.push_back(static_cast<int>(n));
  }
  for (int n : roots) r.node(n, Matrix4::Identity());
  if (r.meshes && r.parts.empty()) {
    refuse_gltf1(path, ext == ".glb");
    input_error(path, "holds no triangle primitives");
  }
}

}  // namespace

std::vector<ModelPart> load_gltf(const std::string& path) {
  tinygltf::Model model;
  Reader r{model, path};
  read_gltf(path, model, r);
  return std::move(r.parts);
}

size_t gltf_camera_count(const std::string& path) {
  tinygltf::Model model;
  Reader r{model, path, false};
  read_gltf(path, model, r);
  return r.cameras.size();
}

ModelCamera load_gltf_camera(const std::string& path, int index) {
  tinygltf::Model model;
  Reader r{model, path, false};
  read_gltf(path, model, r);
  if (index < 0 || index >= static_cast<int>(r.cameras.size()))
    input_error(path, "has {} camera node(s) in its scene: no camera {}", r.cameras.size(), index);
  const auto& [c, world] = r.cameras[index];
  const std::string where = fmt::format("{}: camera {}", path, c);
  if (c >= static_cast<int>(model.cameras.size())) input_error(where, "does not exist");
  const tinygltf::Camera& cam = model.cameras[c];
  if (cam.type != "perspective")
    input_error(where, "is {}: splat's camera is a perspective pinhole",
                cam.type.empty() ? "untyped" : cam.type);
  const tinygltf::PerspectiveCamera& p = cam.perspective;
  if (!(p.yfov > 0 && p.yfov < 3.14159) || !(p.znear > 0))
    input_error(where, "yfov {} or znear {} out of range", p.yfov, p.znear);
  // A camera looks down its node's -z with +y up (glTF 2.0, section 3.10.1); the node's scale,
  // if any, changes no direction but is taken out of them.
  ModelCamera g;
  const Eigen::Matrix3d rotation = world.block<3, 3>(0, 0);
  g.eye = world.block<3, 1>(0, 3);
  const Vec3 forward = -rotation.col(2), up = rotation.col(1);
  if (!(forward.norm() > 0) || !(up.norm() > 0) || !forward.allFinite() || !up.allFinite())
    input_error(where, "its node's matrix has no direction");
  g.target = g.eye + forward.normalized();
  g.up = up.normalized();
  g.fov_y_deg = p.yfov * 180 / 3.14159265358979323846;
  g.near = p.znear;
  g.aspect = p.aspectRatio > 0 ? p.aspectRatio : 0;
  return g;
}

}  // namespace splat
