#include "mesh/io/load.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <regex>
#include <set>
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
#include "mesh/io/ply_file.hpp"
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

// OpenMesh 9's PLY reader walks off its element list on some malformed headers (a `property`
// before any `element`, found by fuzzing: a crash). So a PLY header is checked first, by
// ply_file's parser under its `words` rule, and refused with its line number (check_ply_header).
// OpenMesh reads an ASCII PLY body word by word, a list's count into an unsigned int: "-1"
// became 4 billion vertex numbers to read (found by fuzzing: a hang). So the body is read here
// the same way first: every value a number, every list count 0 .. 1000 (a face's at least 3),
// every vertex number of a face within the vertices.
void check_ply_ascii_body(const std::string& path, std::istream& in,
                          const std::vector<PlyElement>& elements) {
  long long vertices = 0;
  for (const auto& e : elements)
    if (e.name == "vertex") vertices = e.count;
  std::string word;
  for (const auto& e : elements)
    for (long long item = 0; item < e.count; ++item)
      for (const PlyProperty& property : e.properties) {
        const bool list = property.list;
        const std::string& name = property.name;
        auto where = [&] { return fmt::format("{}: {} {}, property '{}'", path, e.name, item, name); };
        char* end = nullptr;
        if (!list) {
          if (!(in >> word)) input_error(where(), "the PLY body ends early");
          std::strtod(word.c_str(), &end);
          if (*end != '\0') input_error(where(), "'{}' is not a number", word);
          continue;
        }
        if (!(in >> word)) input_error(where(), "the PLY body ends early");
        const long long count = std::strtoll(word.c_str(), &end, 10);
        const bool indices = e.name == "face" && (name == "vertex_indices" || name == "vertex_index");
        if (*end != '\0' || count < (indices ? 3 : 0) || count > 1000)
          input_error(where(), "a list count of '{}'", word);
        for (long long k = 0; k < count; ++k) {
          if (!(in >> word)) input_error(where(), "the PLY body ends early");
          const double v = std::strtod(word.c_str(), &end);
          if (*end != '\0') input_error(where(), "'{}' is not a number", word);
          if (indices && !(v >= 0 && v < static_cast<double>(vertices) && v == std::floor(v)))
            input_error(where(), "vertex number '{}' outside 0 .. {}", word, vertices - 1);
        }
      }
}

// The header by ply_file's parser under its `words` rule (PlyHeaderRule), then an ASCII body
// as OpenMesh will read it (check_ply_ascii_body).
PlyFile check_ply_header(const std::string& path) {
  const PlyFile file = read_ply_header(path, "mesh", PlyHeaderRule::words);
  if (file.format == "ply ascii") {
    std::ifstream in(path, std::ios::binary);
    in.seekg(file.body);
    check_ply_ascii_body(path, in, file.elements);
  }
  return file;
}

// An OBJ's faces as its f lines write them: each corner's vertex and texture coordinate. The
// faces are built from these, not from OpenMesh's half-edge faces, which cannot hold what OBJ
// files carry: a face that visits a vertex twice (a keyhole, an outline bridged to its hole by a
// doubled edge) loses its repeated corners and a wedge; a face wound against its neighbour
// across an edge (a complex edge) is added on copies of its vertices, and its UVs land on other
// corners. OpenMesh still reads the vertices (in the file's order), their normals and colours.
struct ObjFaces {
  std::vector<int> v, vt;               ///< every corner's, 0-based; vt -1 where the corner has none
  std::vector<size_t> start;            ///< face k's corners are [start[k], start[k + 1])
  std::vector<long long> f_line;        ///< face k's place among all the f lines (usemtl's order)
  std::vector<long long> line;          ///< face k's line in the file
  std::vector<Vec2> texcoords;          ///< the vt lines
  long long vertices = 0, f_lines = 0;  ///< v lines, f lines
};

// OpenMesh 9's OBJ reader indexes its vertex and texture coordinate lists with a face's numbers
// unchecked (found by fuzzing: a face before any vertex is a crash). So every face's indices are
// checked first against the vertices, UVs and normals defined before it (the OBJ rule; negative
// indices count back from the last). Returns the faces as written (ObjFaces).
ObjFaces check_obj_indices(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  long long counts[3] = {0, 0, 0};  // v, vt, vn
  ObjFaces faces;
  faces.start.push_back(0);
  std::vector<int> corner_v, corner_vt, sorted;
  std::string line;
  // One stream for all lines, refilled: a stream made per line (and per face corner) was most
  // of this check's 0.09 s on the bunny.
  std::istringstream words;
  for (long long n = 1; std::getline(in, line); ++n) {
    // Lines are skipped as OpenMesh skips them: trimmed of " \t\r\n", then empty, a comment, or
    // starting with other white space such as \v (found by fuzzing: a vertex after a \v was
    // counted here but not there, and a face wrote past the vertex list).
    const size_t start = line.find_first_not_of(" \t\r\n");
    if (start == std::string::npos || line[start] == '#' ||
        std::isspace(static_cast<unsigned char>(line[start])))
      continue;
    words.clear();
    words.str(line.substr(start));
    std::string key;
    words >> key;
    // OpenMesh's reader keeps only the v, vt and vn lines whose numbers stream in, but resolves
    // a negative index against all the v lines so far (found by fuzzing: a vertex of stray
    // bytes, then "f -2/2 ..." wrote past the vertex list). So such a line is refused here, and
    // the two counts agree.
    double x = 0, y = 0, z = 0;
    const int slot = key == "v" ? 0 : key == "vt" ? 1 : key == "vn" ? 2 : -1;
    if (slot >= 0) {
      if (!(words >> x >> y) || (slot != 1 && !(words >> z)))
        input_error(fmt::format("{}:{}", path, n), "malformed '{}' line: expected {} numbers", key,
                    slot == 1 ? 2 : 3);
      // OpenMesh reads doubles and stores floats: past float's range a coordinate becomes inf,
      // and its reader then wrote past its lists (found by fuzzing: "v 1 1 1e300").
      constexpr double kMax = std::numeric_limits<float>::max();
      if (!(std::abs(x) <= kMax && std::abs(y) <= kMax && std::abs(z) <= kMax))
        input_error(fmt::format("{}:{}", path, n), "'{}' line: a number beyond a float's range", key);
      ++counts[slot];
      if (slot == 1) faces.texcoords.emplace_back(x, y);
    }
    if (key != "f" && key != "l" && key != "p") continue;
    int corners = 0;
    corner_v.clear(), corner_vt.clear();
    for (std::string corner; words >> corner; ++corners) {
      // An empty vertex number ("/1") or a face of no corners trips an assertion in Debian's
      // OpenMesh build (found by fuzzing): an abort.
      if (corner.front() == '/')
        input_error(fmt::format("{}:{}", path, n), "face corner '{}' has no vertex number", corner);
      // Its fields between slashes, as getline(fields, number, '/') splits them: no field after
      // a final slash.
      int slot = 0;
      std::string number;
      corner_v.push_back(-1), corner_vt.push_back(-1);
      for (size_t pos = 0; pos < corner.size() && slot < 3; ++slot) {
        const size_t slash = std::min(corner.find('/', pos), corner.size());
        number.assign(corner, pos, slash - pos);
        pos = slash + 1;
        if (number.empty()) continue;  // "1//3": no UV
        char* end = nullptr;
        const long long i = std::strtoll(number.c_str(), &end, 10);
        if (*end != '\0' || i == 0 || (i > 0 ? i > counts[slot] : i < -counts[slot]))  // no -i: LLONG_MIN
          input_error(fmt::format("{}:{}", path, n),
                      "face corner '{}' refers to {} {} of the {} defined before it", corner,
                      slot == 0   ? "vertex"
                      : slot == 1 ? "texture coordinate"
                                  : "normal",
                      number, counts[slot]);
        if (slot < 2)
          (slot == 0 ? corner_v : corner_vt).back() = static_cast<int>(i > 0 ? i - 1 : counts[slot] + i);
      }
    }
    if (corners < (key == "f" ? 3 : 1))
      input_error(fmt::format("{}:{}", path, n), "'{}' with {} corners", key, corners);
    if (key != "f") continue;
    // OpenMesh adds no face for an f line of fewer than three vertices (f 1 2 1), and neither
    // does this (validation would drop it as degenerate).
    const long long f_line = faces.f_lines++;
    sorted = corner_v;
    std::sort(sorted.begin(), sorted.end());
    if (std::unique(sorted.begin(), sorted.end()) - sorted.begin() < 3) continue;
    faces.v.insert(faces.v.end(), corner_v.begin(), corner_v.end());
    faces.vt.insert(faces.vt.end(), corner_vt.begin(), corner_vt.end());
    faces.start.push_back(faces.v.size());
    faces.f_line.push_back(f_line);
    faces.line.push_back(n);
  }
  faces.vertices = counts[0];
  return faces;
}

// OpenMesh 9's OFF reader reserves whatever its header counts say (found by fuzzing: a header of
// "OFF 0 ]]]" asked for 4.6 GB). So an ASCII OFF header must hold three whole counts, and the
// vertices and faces they promise must fit in the file (each takes at least 2 bytes).
void check_off_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  in >> magic;
  // [ST][C][N][4][n]OFF, as OpenMesh reads it; anything else is not an OFF file.
  static const std::regex off_magic("^(ST)?C?N?4?n?OFF$");
  if (!std::regex_match(magic, off_magic)) input_error(path, "not an OFF file (its first word is not OFF)");
  const auto size = static_cast<long long>(std::filesystem::file_size(path));
  long long counts[3] = {-1, -1, -1};
  // OpenMesh takes the counts from the line after the magic word, whatever follows it on its
  // own line (found by fuzzing: "OFF 0 3 0" then garbage reserved 4.6 GB). So that line must
  // hold nothing else, or "BINARY".
  std::string rest;
  std::getline(in, rest);
  rest.erase(0, rest.find_first_not_of(" \t\r"));
  rest.erase(rest.find_last_not_of(" \t\r") + 1);
  if (!rest.empty() && rest != "BINARY")
    input_error(path, "malformed OFF header: '{}' after {} (the counts go on the next line)", rest, magic);
  if (rest == "BINARY") {
    // "OFF BINARY": three 32-bit counts of either byte order; the smaller reading is the bound.
    for (long long& c : counts) {
      unsigned char b[4] = {0, 0, 0, 0};
      in.read(reinterpret_cast<char*>(b), 4);
      const long long little = b[0] | b[1] << 8 | b[2] << 16 | static_cast<long long>(b[3]) << 24;
      const long long big = b[3] | b[2] << 8 | b[1] << 16 | static_cast<long long>(b[0]) << 24;
      c = std::min(little, big);
    }
    if (!in) input_error(path, "malformed OFF header: the binary counts are cut short");
  } else {
    std::string comment;
    for (long long& c : counts) {
      while (in >> std::ws && in.peek() == '#') std::getline(in, comment);
      if (!(in >> c) || c < 0)
        input_error(path, "malformed OFF header: expected vertex, face and edge counts");
    }
  }
  if (counts[0] > size / 2 || counts[1] > size / 2 - counts[0])  // no sum: it may overflow
    input_error(path, "OFF header promises {} vertices and {} faces, more than a file of {} bytes can hold",
                counts[0], counts[1], size);
  if (rest == "BINARY") return;
  // The body, read as OpenMesh reads it (so the two cannot drift apart): per vertex three
  // numbers (six with N) from the stream and then the rest of its line; per face a corner count
  // and that many vertex numbers from the stream, and with C the rest of its line. A negative
  // corner count looped without end, and a vertex line short of numbers shifted every later
  // read until a face count of 4444... overflowed into 4 billion corners (found by fuzzing).
  // Each face must be a corner count of at least 3 and that many vertex numbers in range.
  const bool normals = magic.find('N') != std::string::npos;
  const bool face_colors = magic.find('C') != std::string::npos;
  std::string line;
  std::getline(in, line);  // the end of the counts line
  for (long long v = 0; v < counts[0]; ++v) {
    double x = 0;
    for (int c = 0; c < (normals ? 6 : 3); ++c)
      if (!(in >> x)) input_error(path, "malformed OFF vertex {}: expected {} numbers", v, normals ? 6 : 3);
    std::getline(in, line);  // colors and texture coordinates may follow
  }
  for (long long f = 0; f < counts[1]; ++f) {
    long long corners = 0;
    if (!(in >> corners) || corners < 3 || corners > 1000)
      input_error(path, "malformed OFF face {}: a corner count of at least 3 is needed", f);
    for (long long c = 0; c < corners; ++c) {
      long long index = -1;
      if (!(in >> index) || index < 0 || index >= counts[0])
        input_error(path, "OFF face {} refers to a vertex outside 0 .. {}", f, counts[0] - 1);
    }
    if (face_colors) std::getline(in, line);
  }
}

// OpenMesh's PLY reader takes a vertex's UV from properties named u, v (or s, t); MeshLab writes
// texture_u, texture_v, which it ignores: the mesh would have no UVs. And it reads a header word by
// word, so a line of no keyword (check_ply_header lets one pass) derails it. Such a file is read
// from a copy whose header (`file`'s lines) names the UVs u, v and makes those lines comments,
// its lines ended by "\n" alone, its format line second (OpenMesh reads the two words after "ply" as the
// format: a comment first made it refuse the file, or loop without end where the comment's third word is not
// a number, found by fuzzing), the body byte for byte the same. Returns the path to read and, for a copy,
// sets `copy` to remove it after.
std::string ply_for_openmesh(const std::string& path, const PlyFile& file, std::string& copy) {
  static const std::set<std::string> keywords = {"ply",     "format",   "element",   "property",
                                                 "comment", "obj_info", "end_header"};
  std::string header, format;
  bool renamed = file.crlf;  // OpenMesh takes a '\r' after end_header for the body's first byte
  for (const PlyHeaderLine& l : file.lines) {
    std::string line = l.text;
    std::istringstream words(line);
    std::string key, type, name;
    words >> key >> type >> name;
    if (key == "property" && (name == "texture_u" || name == "texture_v")) {
      line = "property " + type + " " + name.substr(8);
      renamed = true;
    } else if (!key.empty() && !keywords.count(key)) {
      line = "comment " + line;
      renamed = true;
    }
    if (key == "format") {
      format = line + "\n";
      renamed |= l.number != 2;
      continue;
    }
    header += line + "\n";
  }
  if (!renamed) return path;
  header.insert(header.find('\n') + 1, format);  // after "ply" (check_ply_header)
  static std::atomic<int> copies{0};
  std::ifstream in(path, std::ios::binary);
  in.seekg(file.body);
  const std::string body((std::istreambuf_iterator<char>(in)), {});
  copy = (std::filesystem::temp_directory_path() /
          fmt::format("splat-{}-{}-{}", static_cast<long>(::getpid()), copies++,
                      std::filesystem::path(path).filename().string()))
             .string();
  std::ofstream(copy, std::ios::binary) << header << body;
  return copy;
}

// MeshLab names a PLY's texture in its header: "comment TextureFile name.png", against the
// PLY's folder.
void ply_texture_file(const std::string& path, const PlyFile& ply, std::string& file, std::string& where) {
  for (const PlyHeaderLine& l : ply.lines) {
    std::istringstream words(l.text);
    std::string key, name;
    words >> key >> name;
    if (key != "comment" || name != "TextureFile") continue;
    std::string rest;
    std::getline(words, rest);
    rest.erase(0, rest.find_first_not_of(" \t"));
    rest.erase(rest.find_last_not_of(" \t") + 1);
    std::replace(rest.begin(), rest.end(), '\\', '/');
    if (rest.empty()) continue;
    file = (std::filesystem::path(path).parent_path() / rest).lexically_normal().string();
    where = fmt::format("{}:{}", path, l.number);
    return;
  }
}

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
    std::vector<std::array<int, 3>> triangles = triangulate_polygon(p);
    if (triangles.empty())
      input_error(where, "a polygon of {} corners that crosses itself: it cannot be triangulated",
                  idx.size());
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
