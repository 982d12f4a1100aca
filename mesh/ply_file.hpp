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

/// The vertex element as the header declares it.
struct PlyVertices {
  std::string format;  ///< "ply ascii", "ply binary_little_endian" or "ply binary_big_endian"
  long long count = 0;
  std::vector<PlyProperty> properties;
};

/// Reads `path`'s vertex element: `on_header` once with what the header declares (where a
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
