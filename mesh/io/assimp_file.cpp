#include "mesh/io/assimp_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <mutex>
#include <sstream>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/base/input_files.hpp"
#include "core/base/memory_budget.hpp"
#include "core/base/warnings.hpp"
#include "core/image/color.hpp"
#include "core/image/image_io.hpp"
#include "mesh/io/assimp_child.hpp"
#include "mesh/io/assimp_module.hpp"
#include "mesh/io/materials.hpp"
#include "mesh/shape/triangulate.hpp"

namespace splat {

namespace fs = std::filesystem;

namespace {

// A model's faces at most: 2^25, some 7 GB of TriangleMesh corners (positions, UVs, normals,
// colours) before the renderers' own buffers; the memory budget bounds it further.
constexpr long kMaxFaces = 1L << 25;
constexpr double kBytesPerFace = 220;
// An import that takes longer is a parser's loop without end (Assimp's largest files of the
// formats it reads take seconds); $SPLAT_ASSIMP_SECONDS sets another bound.
constexpr double kImportSeconds = 120;

Image constant(const float rgba[4]) {
  // 64 x 64 texels, as an OBJ material's Kd: forward mapping splats its texels.
  return Image(64, 64, Rgba{rgba[0], rgba[1], rgba[2], 1});
}

Image embedded(const assimp::ImportedTexture& t) {
  Image out(t.width, t.height, Image::Uninitialized{});
  for (int y = 0; y < t.height; ++y)
    for (int x = 0; x < t.width; ++x) {
      const uint8_t* v = &t.rgba[(static_cast<size_t>(y) * t.width + x) * 4];
      out.at(x, y) = Rgba{srgb_to_linear(v[0] / 255.0f), srgb_to_linear(v[1] / 255.0f),
                          srgb_to_linear(v[2] / 255.0f), v[3] / 255.0f};
    }
  return out;
}

Address address_of(int mode) {
  // aiTextureMapMode: wrap, clamp, decal (black outside), mirror.
  return mode == 1   ? Address::clamp
         : mode == 2 ? Address::border
         : mode == 3 ? Address::mirror
                     : Address::wrap;
}

// The material's texture (or colour) as splat's linear RGBA. A texture that is not there (not
// shipped with the model, a Blender procedural's name, an embedded index past the file's) is
// the material's colour instead, said once, as viewers do.
Image material_image(const assimp::ImportedScene& s, const assimp::ImportedMaterial& m,
                     const std::string& path, const std::string& where) {
  if (m.texture.empty()) return constant(m.diffuse);
  if (m.texture[0] == '*') {
    const int index = std::atoi(m.texture.c_str() + 1);
    if (index >= 0 && index < static_cast<int>(s.textures.size())) return embedded(s.textures[index]);
    warn(where, fmt::format("its texture '{}' names no embedded texture ({} embedded): its colour instead",
                            m.texture, s.textures.size()));
    return constant(m.diffuse);
  }
  const std::string file = find_named_file(m.texture, path);
  if (!file.empty()) return read_image(file, ColorSpace::automatic).image;
  warn(where, fmt::format("its texture '{}' is not there: its colour instead", m.texture));
  return constant(m.diffuse);
}

Vec3 vec3(const float v[3]) {
  return {v[0], v[1], v[2]};
}

// The scene as the child sent it, checked before any index into it is followed: its arrays of
// the sizes their vertices and texels make, its faces' corners among its vertices. Assimp's own
// validation runs in the child, but the reply crosses a pipe from a process that may have been
// corrupted: what does not add up is refused, never read past.
void check_reply(const assimp::ImportedScene& s, const std::string& path) {
  for (const assimp::ImportedMesh& m : s.meshes) {
    const size_t n = m.positions.size() / 3;
    const bool sizes = m.positions.size() % 3 == 0 && (m.uvs.empty() || m.uvs.size() == 2 * n) &&
                       (m.normals.empty() || m.normals.size() == 3 * n) &&
                       (m.colors.empty() || m.colors.size() == 4 * n) && m.triangles.size() % 3 == 0;
    uint64_t polygon_corners = 0;
    for (const uint32_t k : m.polygon_sizes) polygon_corners += k;
    const bool polygons =
        polygon_corners == m.polygon_corners.size() &&
        std::all_of(m.polygon_sizes.begin(), m.polygon_sizes.end(), [](uint32_t k) { return k > 3; });
    auto among_vertices = [&](const std::vector<uint32_t>& c) {
      return std::all_of(c.begin(), c.end(), [&](uint32_t v) { return v < n; });
    };
    const bool corners = among_vertices(m.triangles) && among_vertices(m.polygon_corners);
    if (!sizes || !polygons || !corners)
      input_error(path, "{}: Assimp's scene does not add up ({})", m.where,
                  !sizes      ? "arrays of other sizes than its vertices'"
                  : !polygons ? "polygons of other sizes than their corners'"
                              : "a face's corner past its vertices");
  }
  for (const assimp::ImportedTexture& t : s.textures)
    if (!(t.width > 0 && t.height > 0 && t.rgba.size() == static_cast<size_t>(t.width) * t.height * 4))
      input_error(path, "embedded texture '{}': Assimp's scene does not add up ({} x {}, {} bytes)", t.name,
                  t.width, t.height, t.rgba.size());
}

// A mesh's triangles: the file's, then its polygons' as splat's OBJ reader cuts them
// (triangulate_polygon), so the two readers agree on a concave polygon, which Assimp 5.2's
// aiProcess_Triangulate cuts into triangles that reach out of it and overlap. A polygon that
// crosses itself (a quad folded across its diagonal, as one of Khronos's duck.dae has) is fanned
// from its first corner, as Assimp's step and viewers draw it, and counted in one warning.
std::vector<uint32_t> triangles_of(const assimp::ImportedMesh& m, const std::string& path) {
  std::vector<uint32_t> out = m.triangles;
  std::vector<Vec3> corners;
  size_t at = 0, fanned = 0;
  for (size_t k = 0; k < m.polygon_sizes.size(); ++k) {
    const uint32_t* c = m.polygon_corners.data() + at;
    const uint32_t n = m.polygon_sizes[k];
    corners.clear();
    for (uint32_t i = 0; i < n; ++i) corners.push_back(vec3(&m.positions[3 * c[i]]));
    PolygonFault fault;
    const std::vector<std::array<int, 3>> triangles = triangulate_polygon(corners, &fault);
    if (triangles.empty() && fault != PolygonFault::crosses_itself)
      input_error(path, "{}, polygon {}: {}", m.where, k, polygon_fault_text(fault, n));
    if (triangles.empty()) {
      ++fanned;
      for (uint32_t i = 1; i + 1 < n; ++i) out.insert(out.end(), {c[0], c[i], c[i + 1]});
    }
    for (const auto& t : triangles) out.insert(out.end(), {c[t[0]], c[t[1]], c[t[2]]});
    at += n;
  }
  if (fanned)
    warn(fmt::format("{}: {}", path, m.where),
         fmt::format("{} polygons cross themselves: fanned from their first corners", fanned));
  return out;
}

AssimpModel convert(const assimp::ImportedScene& s, const std::string& path) {
  check_reply(s, path);
  AssimpModel model;
  model.format = s.format;
  std::vector<std::vector<uint32_t>> triangles;
  size_t faces = 0;
  for (const auto& m : s.meshes) {
    triangles.push_back(triangles_of(m, path));
    faces += triangles.back().size() / 3;
  }
  check_memory_budget(faces * kBytesPerFace, path, fmt::format("its {} faces", faces));
  // Per material in use, one part: the meshes' triangles appended in node order.
  const int materials = std::max<int>(1, static_cast<int>(s.materials.size()));
  for (int id = 0; id < materials; ++id) {
    ModelPart part;
    TriangleMesh& mesh = part.mesh;
    bool uvs = true, normals = true, colors = false;
    std::vector<size_t> meshes;  // of s.meshes, those of this material
    for (size_t i = 0; i < s.meshes.size(); ++i)
      if (const auto& m = s.meshes[i];
          std::clamp(m.material, 0, materials - 1) == id && !triangles[i].empty()) {
        meshes.push_back(i);
        uvs = uvs && !m.uvs.empty(), normals = normals && !m.normals.empty(),
        colors = colors || !m.colors.empty();
      }
    if (meshes.empty()) continue;
    for (const size_t i : meshes) {
      const assimp::ImportedMesh* m = &s.meshes[i];
      const std::vector<uint32_t>& corners = triangles[i];
      const int base = static_cast<int>(mesh.positions.size());
      const size_t n = m->positions.size() / 3;
      for (size_t v = 0; v < n; ++v) mesh.positions.push_back(vec3(&m->positions[3 * v]));
      for (size_t t = 0; t + 2 < corners.size(); t += 3) {
        std::array<int, 3> f;
        std::array<Vec2, 3> uv;
        std::array<Vec3, 3> nv, cv;
        for (int k = 0; k < 3; ++k) {
          const uint32_t v = corners[t + k];
          f[k] = base + static_cast<int>(v);
          if (uvs) uv[k] = {m->uvs[2 * v], m->uvs[2 * v + 1]};
          if (normals) nv[k] = vec3(&m->normals[3 * v]).normalized();
          cv[k] = m->colors.empty() ? Vec3(1, 1, 1)
                                    : Vec3(m->colors[4 * v], m->colors[4 * v + 1], m->colors[4 * v + 2]);
        }
        mesh.faces.push_back(f);
        if (uvs) mesh.uvs.push_back(uv);
        if (normals) mesh.normals.push_back(nv);
        if (colors) mesh.colors.push_back(cv);
      }
    }
    part.where =
        fmt::format("{}: {}", path,
                    meshes.size() == 1 ? s.meshes[meshes[0]].where : fmt::format("{} meshes", meshes.size()));
    if (id < static_cast<int>(s.materials.size())) {
      const assimp::ImportedMaterial& m = s.materials[id];
      const std::string where = fmt::format("{}: material {} '{}'", path, id, m.name);
      part.where += fmt::format(", material {} '{}'", id, m.name);
      part.base_color = material_image(s, m, path, where);
      part.address = Addressing(address_of(m.wrap_u), address_of(m.wrap_v));
    } else {
      const float white[4] = {1, 1, 1, 1};
      part.base_color = constant(white);
    }
    part.report = validate(mesh);
    if (mesh.face_count() == 0) continue;
    if (!normals || mesh.normals.size() != mesh.face_count() ||
        std::any_of(mesh.normals.begin(), mesh.normals.end(), [](const std::array<Vec3, 3>& c) {
          return !(c[0].allFinite() && c[1].allFinite() && c[2].allFinite());
        })) {
      mesh.normals.clear();
      compute_normals(mesh);
    }
    model.parts.push_back(std::move(part));
  }
  if (model.parts.empty())
    input_error(path, "Assimp's {} found no triangles in it", s.format.empty() ? "importer" : s.format);
  for (const auto& c : s.cameras) {
    ModelCamera k;
    k.eye = vec3(c.eye), k.target = vec3(c.target), k.up = vec3(c.up);
    const double aspect = c.aspect > 0 ? c.aspect : 4.0 / 3.0;
    k.fov_y_deg = 2 * std::atan(std::tan(c.fov_x_deg * M_PI / 360) / aspect) * 180 / M_PI;
    k.near = c.near > 0 ? c.near : 0.01;
    k.aspect = c.aspect;
    if ((k.target - k.eye).norm() > 0 && k.up.norm() > 0 && k.fov_y_deg > 0 && k.fov_y_deg < 179)
      model.cameras.push_back(k);
  }
  if (s.animations > 0 || s.bones > 0 || s.morph_targets > 0)
    model.notes.push_back(fmt::format("{} animations, {} bones, {} morph targets: rendered in the bind pose",
                                      s.animations, s.bones, s.morph_targets));
  if (s.skipped_primitives > 0)
    model.notes.push_back(
        fmt::format("{} meshes of points or lines only: not rendered", s.skipped_primitives));
  return model;
}

}  // namespace

bool assimp_reads(const std::string& path) {
  const std::string e = lower_extension(path);
  return !e.empty() && assimp::module(path).reads_extension(e);
}

std::vector<std::string> assimp_extensions() {
  std::vector<std::string> out;
  std::stringstream list(assimp::module("the formats splat reads").extensions());
  for (std::string e; std::getline(list, e, ';');) {
    const size_t dot = e.find('.');
    if (dot != std::string::npos) out.push_back(lower_case(e.substr(dot + 1)));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::shared_ptr<const AssimpModel> load_assimp(const std::string& path) {
  require_readable_file(path);
  note_input_file(path);
  // One model kept: a model file is framed, then built, then its camera read, all from one import.
  static std::mutex mutex;
  static std::string kept_key;
  static std::shared_ptr<const AssimpModel> kept;
  std::error_code ec;
  const std::string key = fmt::format("{}|{}|{}", fs::absolute(path).string(), fs::file_size(path, ec),
                                      fs::last_write_time(path, ec).time_since_epoch().count());
  std::lock_guard lock(mutex);
  if (kept && kept_key == key) return kept;
  assimp::ImportedScene scene;
  std::string error;
  const char* seconds = std::getenv("SPLAT_ASSIMP_SECONDS");
  const double timeout = seconds && std::atof(seconds) > 0 ? std::atof(seconds) : kImportSeconds;
  if (!assimp::read_in_child(assimp::module(path), path, kMaxFaces, timeout, scene, error))
    input_error(path, "{}", error);
  kept = std::make_shared<AssimpModel>(convert(scene, path));
  kept_key = key;
  return kept;
}

}  // namespace splat
