#include "mesh/io/obj.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/base/error.hpp"

namespace splat {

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
    // OpenMesh's reader adds a face in time quadratic in its corners (its add_face and
    // remove_duplicated_vertices): 1 s at 64,000, 9 s at 200,000.
    constexpr int kMaxFaceCorners = 1 << 16;
    if (corners > kMaxFaceCorners)
      input_error(fmt::format("{}:{}", path, n), "'f' with {} corners: more than splat reads ({})", corners,
                  kMaxFaceCorners);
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

}  // namespace splat
