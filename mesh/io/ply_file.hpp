#pragma once
/// PLY files (ASCII, binary little- and big-endian): the header and the vertex element's scalar
/// properties, read one vertex at a time. The readers of surfel clouds (point_cloud.hpp) and of
/// Gaussian splat scenes (gaussian_cloud.hpp) take their fields from it by property name.

#include <algorithm>
#include <bit>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

namespace splat {

enum class PlyType { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::float32;
  bool list = false;
  PlyType count_type = PlyType::uint8;
};

/// One element as the header declares it.
struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> properties;
  int column(const std::string& property) const;  ///< its index, -1 if there is none
};

/// A line of the header as written, without its "\r".
struct PlyHeaderLine {
  int number = 0;
  std::string text;
};

/// What a header declares: the format ("ply ascii", "ply binary_little_endian" or
/// "ply binary_big_endian") and the elements in the file's order; and its lines, "ply" to
/// end_header (comments such as MeshLab's "TextureFile" are read from them).
struct PlyFile {
  std::string format;
  std::vector<PlyElement> elements;
  std::vector<PlyHeaderLine> lines;
  bool crlf = false;                                      ///< a line ended "\r\n"
  long long body = 0;                                     ///< the body's first byte
  const PlyElement* find(const std::string& name) const;  ///< null if there is none
};

/// Whether `word` is one of the header's keywords (ply, format, element, property, comment,
/// obj_info, end_header).
bool is_ply_keyword(const std::string& word);

/// How strictly a header is read. `lines`: a line of no keyword ("Created by ...") is skipped
/// and a line may hold more words than its kind needs, as other readers allow. `words`, for
/// OpenMesh's reader, which takes a header word by word and is derailed by a line of more or
/// fewer (mesh/io/load.cpp): each line holds exactly its words, obj_info none of the keywords, the
/// first line is "ply" alone, and an element's count fits in the file.
enum class PlyHeaderRule { lines, words };

/// The header alone; an InputError names the file and line of a bad one ("malformed PLY
/// header: ..."), and `what` the file's kind when it cannot be opened.
PlyFile read_ply_header(const std::string& path, const std::string& what,
                        PlyHeaderRule rule = PlyHeaderRule::lines);

/// Reads the elements on_header asks for (a flag an element, in the file's order): on_item for
/// each of their items, in order, with the element's index, its properties' values widened to
/// double, and its place for messages ("file:line: NAME i" in ASCII, "file: NAME i" in binary).
/// Elements not asked for are skipped, those past the last asked for never read. A list
/// property of an element asked for is refused; a count that cannot fit in the file is refused
/// before on_header.
void read_ply_elements(
    const std::string& path, const std::string& what,
    const std::function<std::vector<bool>(const PlyFile&)>& on_header,
    const std::function<void(size_t, const std::vector<double>&, const std::string&)>& on_item);

/// The most entries that one item's list of element `name` holds (0 where it has no lists or
/// the file no such element), the body read through to it: what a check needs of a binary file
/// before another reader takes it (a face of a million corners). A list count past the body or
/// over 10^6 is refused, as read_ply_elements refuses it.
long long ply_longest_list(const std::string& path, const std::string& name);

/// The vertex element as the header declares it.
struct PlyVertices {
  std::string format;  ///< "ply ascii", "ply binary_little_endian" or "ply binary_big_endian"
  long long count = 0;
  std::vector<PlyProperty> properties;
};

/// Reads `path`'s vertex element (read_ply_elements): `on_header` once with what the header declares (where a
/// reader checks the properties it needs), then `on_vertex` for each vertex with its properties'
/// values widened to double, in the header's order, and the vertex's place for messages
/// ("file:line: vertex i" in ASCII, "file: vertex i" in binary). Elements before the vertex are
/// skipped, those after it ignored. An InputError names the file and line of a bad header, and
/// the vertex where the body ends early; `what` names the file's kind ("point cloud") when it
/// cannot be opened. A count that cannot fit in the file is refused before anything is reserved.
void read_ply_vertices(const std::string& path, const std::string& what,
                       const std::function<void(const PlyVertices&)>& on_header,
                       const std::function<void(const std::vector<double>&, const std::string&)>& on_vertex);

/// Appends `value`'s bytes little-endian: the body of a binary_little_endian file, as the
/// writers of clouds and Gaussians make it.
template <class T>
void append_little_endian(std::string& out, T value) {
  char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(T));
  out.append(b, sizeof(T));
}

}  // namespace splat
