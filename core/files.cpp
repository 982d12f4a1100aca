#include "files.hpp"

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "error.hpp"

namespace splat {

namespace fs = std::filesystem;

void write_file_atomic(const std::string& path, const std::string& content) {
  const fs::path dest(path);
  if (!dest.parent_path().empty() && !fs::is_directory(dest.parent_path()))
    input_error(path, "folder '{}' does not exist", dest.parent_path().string());
  const fs::path tmp =
      dest.parent_path() / ("." + dest.filename().string() + ".tmp" + std::to_string(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary);
    out << content;
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      input_error(path, "cannot write file");
    }
  }
  std::error_code ec;
  fs::rename(tmp, dest, ec);
  if (ec) {
    fs::remove(tmp, ec);
    input_error(path, "cannot move the finished file into place: {}", ec.message());
  }
}

}  // namespace splat
