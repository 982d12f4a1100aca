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

void require_readable_file(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) input_error(path, "no such file");
  if (std::filesystem::is_directory(status)) input_error(path, "is a folder, not a file");
  if (::access(path.c_str(), R_OK) != 0) input_error(path, "cannot be read (permission denied)");
}

}  // namespace splat
