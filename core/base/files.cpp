#include "core/base/files.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <csignal>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "core/base/error.hpp"
#include "core/base/input_files.hpp"

namespace splat {

namespace fs = std::filesystem;

namespace {

// The temporary files made so far, for the signal handler: fixed storage, since a handler may
// not allocate. A slot is written before its file exists and not cleared when the file is
// renamed or removed (unlinking a name that is gone is harmless).
constexpr int kSlots = 256, kPathMax = 4096;
char g_temporaries[kSlots][kPathMax];
std::atomic<bool> g_ready[kSlots];  // set once a slot's path is whole (threads claim slots at once)
std::atomic<int> g_temporary_count{0};

void remember_temporary(const std::string& path) {
  // A ring: the files in flight are the newest, and a slot is reused only 256 files later.
  const int slot = g_temporary_count.fetch_add(1) % kSlots;
  g_ready[slot].store(false);
  if (path.size() >= kPathMax) return;
  std::copy(path.begin(), path.end(), g_temporaries[slot]);
  g_temporaries[slot][path.size()] = '\0';
  g_ready[slot].store(true);
}

extern "C" void remove_temporaries_and_reraise(int signal_number) {
  const int n = std::min(g_temporary_count.load(), kSlots);  // slots in use
  for (int i = 0; i < n; ++i)
    if (g_ready[i].load()) ::unlink(g_temporaries[i]);
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

}  // namespace

void remove_temporaries_on_signals() {
  for (int s : {SIGINT, SIGTERM, SIGHUP}) std::signal(s, remove_temporaries_and_reraise);
}

std::string temporary_path_beside(const std::string& dest_path) {
  static std::atomic<int> counter{0};
  const fs::path dest(dest_path);
  if (!dest.parent_path().empty() && !fs::is_directory(dest.parent_path()))
    input_error(dest_path, "folder '{}' does not exist", dest.parent_path().string());
  const std::string name = "." + dest.stem().string() + ".tmp" + std::to_string(::getpid()) + "-" +
                           std::to_string(counter++) + dest.extension().string();
  const std::string path = (dest.parent_path() / name).string();
  remember_temporary(path);
  return path;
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

std::string lower_case(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string lower_extension(const std::string& path) {
  return lower_case(std::filesystem::path(path).extension().string());
}

void require_readable_file(const std::string& path) {
  note_input_file(path);  // a file required to be readable is read: what was made from it depends on it
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) input_error(path, "no such file");
  if (std::filesystem::is_directory(status)) input_error(path, "is a folder, not a file");
  if (::access(path.c_str(), R_OK) != 0) input_error(path, "cannot be read (permission denied)");
}

}  // namespace splat
