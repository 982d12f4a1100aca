#include "mesh/io/load.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <fmt/format.h>

// MeshIO must come before the mesh type (OpenMesh's readers register through it).
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/image/color.hpp"
#include "mesh/io/materials.hpp"
#include "mesh/io/obj.hpp"
#include "mesh/io/off.hpp"
#include "mesh/io/ply_mesh.hpp"
#include "mesh/shape/triangulate.hpp"

namespace splat {

namespace {

struct Traits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  using TexCoord2D = OpenMesh::Vec2d;
  using Color = OpenMesh::Vec3f;  ///< read as display values in [0, 1] (a PLY's bytes / 255)
};
// Polygons as they are in the file: a TriMesh's reader fans them itself and keeps the UVs of
// one fan triangle only, so a textured quad showed the wrong texels on its other half.
using OpenPolyMesh = OpenMesh::PolyMesh_ArrayKernelT<Traits>;

}  // namespace

// A text file saved as UTF-16 (Windows tools' "Unicode"): OpenMesh finds no line it knows in it and
// the mesh would have no faces. Told by its byte order mark, or by a NUL in every other byte.
void refuse_utf16(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char b[8] = {};
  in.read(b, sizeof b);
  const std::streamsize n = in.gcount();
  const auto u = [&](int i) { return static_cast<unsigned char>(b[i]); };
  bool utf16 = n >= 2 && ((u(0) == 0xFF && u(1) == 0xFE) || (u(0) == 0xFE && u(1) == 0xFF));
  if (n == 8) {
    bool odd = true, even = true;
    for (int i = 0; i < 8; ++i) (i % 2 ? odd : even) &= u(i) == 0;
    utf16 = utf16 || odd || even;
  }
  if (utf16) input_error(path, "UTF-16 text: splat reads mesh files as ASCII or UTF-8 (save it so)");
}

TriangleMesh load_mesh(const std::string& path, MeshReport* report) {
  require_readable_file(path);
  // OpenMesh writes its own warnings to stderr; errors here are one line of ours.
  omerr().disable();
  omlog().disable();
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), ::tolower);
  if (extension == ".obj" || extension == ".off" || extension == ".ply") refuse_utf16(path);
  PlyFile ply;  // the header of a PLY, read once for the checks, the copy and the texture's name
  if (extension == ".ply") ply = check_ply_header(path);
  const bool obj = extension == ".obj";
  ObjFaces obj_faces;
  if (obj) obj_faces = check_obj_indices(path);
  if (extension == ".off") check_off_header(path);
  OpenPolyMesh m;
  m.request_halfedge_texcoords2D();
  m.request_vertex_texcoords2D();
  m.request_vertex_normals();
  m.request_vertex_colors();
  OpenMesh::IO::Options options = OpenMesh::IO::Options::FaceTexCoord |
                                  OpenMesh::IO::Options::VertexTexCoord |
                                  OpenMesh::IO::Options::VertexNormal | OpenMesh::IO::Options::VertexColor;
  std::string texture_file, texture_where;
  if (extension == ".ply") ply_texture_file(path, ply, texture_file, texture_where);
  std::string copy;
  const std::string read_path = extension == ".ply" ? ply_for_openmesh(path, ply, copy) : path;
  const bool read = OpenMesh::IO::read_mesh(m, read_path, options);
  if (!copy.empty()) std::filesystem::remove(copy);
  if (!read) input_error(path, "cannot read mesh (not a valid OBJ, PLY, OFF or STL file)");
  if (m.n_faces() == 0 && m.n_vertices() > 0)
    input_error(
        path,
        "{} vertices and no faces: a point cloud is an object {{\"points\": {{\"file\": ...}}}}, not a mesh",
        m.n_vertices());
  if (m.n_faces() == 0) input_error(path, "mesh has no faces");

  TriangleMesh mesh;
  mesh.positions.reserve(m.n_vertices());
  for (auto v : m.vertices()) {
    const auto& p = m.point(v);
    mesh.positions.emplace_back(p[0], p[1], p[2]);
  }
  // An OBJ's faces name the file's vertices; the copies OpenMesh made for a complex edge are
  // not needed (ObjFaces).
  if (obj) {
    if (static_cast<long long>(mesh.positions.size()) < obj_faces.vertices)
      input_error(path, "{} vertices read of the file's {}", mesh.positions.size(), obj_faces.vertices);
    mesh.positions.resize(obj_faces.vertices);
  }
  // OpenMesh's STL reader leaves the requested options set without filling them: STL has
  // neither UVs nor vertex normals, whatever the flags say.
  const std::string ext = lower_extension(path);
  const bool stl = ext == ".stl" || ext == ".stla" || ext == ".stlb";
  bool face_uv = !stl && options.face_has_texcoord(), vertex_uv = !stl && options.vertex_has_texcoord();
  // OpenMesh flags the texture coordinates requested whether or not an OBJ has any: it has UVs
  // where a face names a vt (corners without one take (0, 0)).
  if (obj)
    face_uv = std::any_of(obj_faces.vt.begin(), obj_faces.vt.end(), [](int t) { return t >= 0; }),
    vertex_uv = false;
  // Some readers (STL) flag vertex normals they leave unset: use the file's only if all are real.
  bool vertex_normals = !stl && options.vertex_has_normal();
  for (auto v : m.vertices()) {
    if (!vertex_normals) break;
    const auto& vn = m.normal(v);
    const Vec3 n(vn[0], vn[1], vn[2]);
    vertex_normals = n.allFinite() && n.norm() > 0;
  }
  // Vertex colours (OBJ `v x y z r g b`, PLY red green blue) are display values, as a PLY
  // cloud's are (point_cloud.hpp): decoded from sRGB to linear, as textures are.
  const bool vertex_colors = !stl && options.vertex_has_color();
  std::vector<Vec3> color;
  if (vertex_colors)
    for (auto v : m.vertices()) {
      const auto& c = m.color(v);
      color.emplace_back(srgb_to_linear(c[0]), srgb_to_linear(c[1]), srgb_to_linear(c[2]));
    }
  // An OBJ's materials: each f line's usemtl (ObjFaces::f_line).
  ObjMaterialUse use;
  if (obj) use = read_obj_material_use(path);
  if (!use.names.empty()) {
    if (static_cast<long long>(use.face_material.size()) != obj_faces.f_lines)
      input_error(path, "{} 'f' lines for {} 'usemtl' reads: the faces' materials cannot be told apart",
                  obj_faces.f_lines, use.face_material.size());
    mesh.materials = use.names;
    mesh.material_library = use.library;
    mesh.material_where = use.library_where;
    for (int& id : use.face_material)
      if (id < 0) id = static_cast<int>(use.names.size());  // faces before any usemtl
    if (std::find(use.face_material.begin(), use.face_material.end(), static_cast<int>(use.names.size())) !=
        use.face_material.end())
      mesh.materials.push_back("");
  }
  // Each polygon triangulated in splat (triangulate.hpp), each triangle with its own corners'
  // positions, UVs and normals: an OBJ's from its f lines, another format's from OpenMesh's faces.
  std::vector<int> idx;
  std::vector<Vec2> uv;
  std::vector<Vec3> n, p;
  auto add_polygon = [&](const std::string& where, int material) {
    if (idx.size() < 3) return;
    PolygonFault fault;
    std::vector<std::array<int, 3>> triangles = triangulate_polygon(p, &fault);
    if (triangles.empty()) input_error(where, "{}", polygon_fault_text(fault, idx.size()));
    for (const auto& t : triangles) {
      mesh.faces.push_back({idx[t[0]], idx[t[1]], idx[t[2]]});
      if (face_uv || vertex_uv) mesh.uvs.push_back({uv[t[0]], uv[t[1]], uv[t[2]]});
      if (vertex_normals) mesh.normals.push_back({n[t[0]], n[t[1]], n[t[2]]});
      if (vertex_colors) mesh.colors.push_back({color[idx[t[0]]], color[idx[t[1]]], color[idx[t[2]]]});
      if (!use.names.empty()) mesh.material.push_back(material);
    }
  };
  auto add_corner = [&](int v, const Vec2& t) {
    idx.push_back(v);
    uv.push_back(t);
    const auto& vn = m.normal(OpenMesh::VertexHandle(v));
    n.emplace_back(vn[0], vn[1], vn[2]);
    p.push_back(mesh.positions[v]);
  };
  if (obj) {
    for (size_t k = 0; k + 1 < obj_faces.start.size(); ++k) {
      idx.clear(), uv.clear(), n.clear(), p.clear();
      for (size_t c = obj_faces.start[k]; c < obj_faces.start[k + 1]; ++c) {
        const int t = obj_faces.vt[c];
        add_corner(obj_faces.v[c], t >= 0 ? obj_faces.texcoords[t] : Vec2(0, 0));
      }
      add_polygon(fmt::format("{}:{}", path, obj_faces.line[k]),
                  use.names.empty() ? 0 : use.face_material[obj_faces.f_line[k]]);
    }
  } else {
    for (auto f : m.faces()) {
      idx.clear(), uv.clear(), n.clear(), p.clear();
      for (auto h : m.fh_range(f)) {
        const auto v = m.to_vertex_handle(h);
        const auto& t = face_uv ? m.texcoord2D(h) : m.texcoord2D(v);
        add_corner(v.idx(), Vec2(t[0], t[1]));
      }
      add_polygon(fmt::format("{}: face {}", path, f.idx()), 0);
    }
  }
  mesh.texture_file = texture_file;
  if (!texture_file.empty()) mesh.material_where = texture_where;
  MeshReport r = validate(mesh);
  if (mesh.faces.empty())
    input_error(path, "mesh has no valid faces ({} read, all degenerate or non-finite)", r.faces_read);
  if (!vertex_normals) compute_normals(mesh);
  for (auto& corners : mesh.normals)
    for (Vec3& nn : corners)
      if (nn.norm() > 0) nn.normalize();
  if (report) *report = r;
  return mesh;
}

}  // namespace splat
