#include "core/base/input_files.hpp"

#include <algorithm>
#include <atomic>
#include <mutex>

namespace splat {

namespace {

std::mutex g_lock;
std::vector<InputFileRecord*> g_records;  // alive, under g_lock
std::atomic<int> g_alive{0};              // their count, read without the lock

}  // namespace

InputFile input_file_now(const std::string& path) {
  std::error_code ec;
  InputFile f{std::filesystem::absolute(path, ec).lexically_normal().string(), 0, {}};
  if (ec) f.path = path;
  const uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec) f.size = size;
  const auto modified = std::filesystem::last_write_time(path, ec);
  if (!ec) f.modified = modified;
  return f;
}

bool unchanged(const std::vector<InputFile>& files) {
  return std::all_of(files.begin(), files.end(),
                     [](const InputFile& f) { return input_file_now(f.path) == f; });
}

void note_input_file(const std::string& path) {
  if (g_alive.load(std::memory_order_acquire) == 0) return;
  const InputFile f = input_file_now(path);
  std::lock_guard<std::mutex> lock(g_lock);
  for (InputFileRecord* r : g_records)
    if (std::none_of(r->m_files.begin(), r->m_files.end(),
                     [&](const InputFile& g) { return g.path == f.path; }))
      r->m_files.push_back(f);
}

InputFileRecord::InputFileRecord() {
  std::lock_guard<std::mutex> lock(g_lock);
  g_records.push_back(this);
  g_alive.fetch_add(1, std::memory_order_release);
}

InputFileRecord::~InputFileRecord() {
  std::lock_guard<std::mutex> lock(g_lock);
  g_records.erase(std::find(g_records.begin(), g_records.end(), this));
  g_alive.fetch_sub(1, std::memory_order_release);
}

std::vector<InputFile> InputFileRecord::files() const {
  std::lock_guard<std::mutex> lock(g_lock);
  return m_files;
}

}  // namespace splat
