#include "mesh/io/materials.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/base/input_files.hpp"
#include "core/base/warnings.hpp"

namespace splat {

namespace fs = std::filesystem;

namespace {

// The line after its keyword, trimmed: a name or file name, spaces and all.
std::string rest_of_line(const std::string& line, size_t keyword_end) {
  std::string s = line.substr(std::min(keyword_end, line.size()));
  s.erase(0, s.find_first_not_of(" \t"));
  s.erase(s.find_last_not_of(" \t\r\n") + 1);
  return s;
}

// A file named in an MTL or OBJ, against the folder of the file naming it; `\` read as `/`.
std::string resolve_beside(const std::string& name, const std::string& file) {
  std::string n = name;
  std::replace(n.begin(), n.end(), '\\', '/');
  const fs::path p(n);
  return p.is_absolute() ? p.lexically_normal().string()
                         : (fs::path(file).parent_path() / p).lexically_normal().string();
}

// map_Kd's file: what follows its options (-o u v w, -s u v w, -t u v w take three numbers;
// -bm, -mm take one or two; -blendu, -blendv, -clamp, -cc, -imfchan, -texres take one).
std::string map_file(const std::string& args) {
  std::istringstream words(args);
  std::vector<std::string> w;
  for (std::string x; words >> x;) w.push_back(x);
  size_t i = 0;
  auto number = [](const std::string& s) {
    char* end = nullptr;
    std::strtod(s.c_str(), &end);
    return !s.empty() && *end == '\0';
  };
  while (i < w.size() && w[i].size() > 1 && w[i][0] == '-') {
    const std::string option = w[i++];
    if (option == "-o" || option == "-s" || option == "-t") {
      for (int k = 0; k < 3 && i < w.size() && number(w[i]); ++k) ++i;
    } else if (option == "-mm") {
      for (int k = 0; k < 2 && i < w.size() && number(w[i]); ++k) ++i;
    } else if (i < w.size()) {
      ++i;  // one value
    }
  }
  // The rest, spaces kept as they stand between the remaining words.
  std::string file;
  for (; i < w.size(); ++i) file += (file.empty() ? "" : " ") + w[i];
  return file;
}

}  // namespace

namespace {

// The file in `folder` named `name`, or one whose name differs from it only in case; "" if none.
std::string in_folder(const fs::path& folder, const std::string& name) {
  std::error_code ec;
  if (fs::is_regular_file(folder / name, ec)) return (folder / name).lexically_normal().string();
  const std::string want = lower_case(name);
  for (const auto& e : fs::directory_iterator(folder.empty() ? fs::path(".") : folder, ec))
    if (lower_case(e.path().filename().string()) == want && e.is_regular_file(ec)) return e.path().string();
  return "";
}

}  // namespace

std::string find_named_file(const std::string& written, const std::string& file) {
  std::string n = written;
  std::replace(n.begin(), n.end(), '\\', '/');
  if (n.rfind("//", 0) == 0) n = n.substr(2);  // Blender's "relative to the .blend file"
  if (n.size() >= 2 && std::isalpha(static_cast<unsigned char>(n[0])) && n[1] == ':')
    n = n.substr(2);  // a drive
  const fs::path written_path(n), folder = fs::path(file).parent_path();
  std::vector<fs::path> tries;
  if (written_path.is_absolute()) tries.push_back(written_path.lexically_normal());
  tries.push_back((folder / written_path.relative_path()).lexically_normal());
  for (const fs::path& p : tries)
    if (std::string f = in_folder(p.parent_path(), p.filename().string()); !f.empty()) return f;
  return written_path.filename().empty() ? "" : in_folder(folder, written_path.filename().string());
}

std::vector<Material> read_mtl(const std::string& path) {
  note_input_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) input_error(path, "no such file (the OBJ's mtllib)");
  std::vector<Material> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::string where = fmt::format("{}:{}", path, n);
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key.empty() || key[0] == '#') continue;
    const size_t key_end = line.find(key) + key.size();
    if (key == "newmtl") {
      out.push_back({rest_of_line(line, key_end), Vec3(1, 1, 1), "", where, ""});
      // Only a face's `usemtl` without a name can name it: viewers take it, so does splat.
      if (out.back().name.empty()) warn(where, "newmtl without a name");
      continue;
    }
    if (out.empty()) continue;  // statements before any newmtl belong to none
    if (key == "Kd") {
      double r = 0, g = 0, b = 0;
      if (!(words >> r >> g >> b) || !std::isfinite(r) || !std::isfinite(g) || !std::isfinite(b))
        input_error(where, "Kd takes three numbers");
      out.back().kd = Vec3(r, g, b);
    } else if (key == "map_Kd") {
      const std::string file = map_file(rest_of_line(line, key_end));
      if (file.empty()) input_error(where, "map_Kd names no file");
      out.back().map_kd = find_named_file(file, path);
      out.back().map_where = where;
      if (out.back().map_kd.empty())
        input_error(where, "map_Kd file '{}' does not exist", resolve_beside(file, path));
    }
  }
  return out;
}

ObjMaterialUse read_obj_material_use(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  ObjMaterialUse use;
  int current = -1;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const size_t start = line.find_first_not_of(" \t\r\n");
    if (start == std::string::npos || line[start] == '#') continue;
    const std::string body = line.substr(start);
    auto is = [&](const char* key) {
      const size_t k = std::strlen(key);
      return body.compare(0, k, key) == 0 && (body.size() == k || body[k] == ' ' || body[k] == '\t');
    };
    if (is("f")) {
      use.face_material.push_back(current);
    } else if (is("usemtl")) {
      const std::string name = rest_of_line(body, 6);
      auto it = std::find(use.names.begin(), use.names.end(), name);
      current = static_cast<int>(it - use.names.begin());
      if (it == use.names.end()) use.names.push_back(name);
    } else if (is("mtllib") && use.library.empty()) {
      use.library = resolve_beside(rest_of_line(body, 6), path);
      use.library_where = fmt::format("{}:{}", path, n);
    }
  }
  return use;
}

}  // namespace splat
