#include "mesh/io/off.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/base/error.hpp"

namespace splat {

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

}  // namespace splat
