#include "files.hpp"

#include <atomic>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "error.hpp"

namespace splat {

namespace fs = std::filesystem;

std::string temporary_path_beside(const std::string& dest_path) {
  static std::atomic<int> counter{0};
  const fs::path dest(dest_path);
  if (!dest.parent_path().empty() && !fs::is_directory(dest.parent_path()))
    input_error(dest_path, "folder '{}' does not exist", dest.parent_path().string());
  const std::string name = "." + dest.stem().string() + ".tmp" + std::to_string(::getpid()) + "-" +
                           std::to_string(counter++) + dest.extension().string();
  return (dest.parent_path() / name).string();
}

void move_into_place(const std::string& tmp, const std::string& dest) {
  std::error_code ec;
  fs::rename(tmp, dest, ec);
  if (ec) {
    fs::remove(tmp, ec);
    input_error(dest, "cannot move the finished file into place: {}", ec.message());
  }
}

void write_file_atomic(const std::string& path, const std::string& content) {
  const std::string tmp = temporary_path_beside(path);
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
  move_into_place(tmp, path);
}

}  // namespace splat
