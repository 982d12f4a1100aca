#include "mesh/io/ply_mesh.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/base/error.hpp"

namespace splat {

namespace {

// A list's entries at most (a face's corners), ASCII or binary: OpenMesh's reader is quadratic in
// a face's corners.
constexpr long long kMaxPlyListCount = 1000;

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
        if (*end != '\0' || count < (indices ? 3 : 0) || count > kMaxPlyListCount)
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

}  // namespace

PlyFile check_ply_header(const std::string& path) {
  const PlyFile file = read_ply_header(path, "mesh", PlyHeaderRule::words);
  if (file.format == "ply ascii") {
    std::ifstream in(path, std::ios::binary);
    in.seekg(file.body);
    check_ply_ascii_body(path, in, file.elements);
  } else if (const PlyElement* face = file.find("face");
             face && std::any_of(face->properties.begin(), face->properties.end(),
                                 [](const PlyProperty& p) { return p.list; })) {
    // A binary face's corners as the ASCII check bounds them: OpenMesh's reader adds a face in
    // time quadratic in its corners (seconds for a face of 200,000).
    const long long corners = ply_longest_list(path, "face");
    if (corners > kMaxPlyListCount)
      input_error(path, "a face of {} corners: more than splat reads ({})", corners, kMaxPlyListCount);
  }
  return file;
}

std::string ply_for_openmesh(const std::string& path, const PlyFile& file, std::string& copy) {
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
    } else if (!key.empty() && !is_ply_keyword(key)) {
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

}  // namespace splat
