#pragma once
/// The input files a piece of work reads, each with its size and modification time, so that what
/// was made from them can be reused while none of them has changed (splat/scene/object_cache.hpp).
/// The readers note every file they open (note_input_file); an InputFileRecord collects the
/// notes made while it lives, on any thread.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace splat {

struct InputFile {
  std::string path;
  uintmax_t size = 0;
  std::filesystem::file_time_type modified{};
  bool operator==(const InputFile&) const = default;
};

/// The file as it is now on disk; size 0 and the epoch where it cannot be looked at.
InputFile input_file_now(const std::string& path);

/// True if every file is as it was noted (same size, same modification time).
bool unchanged(const std::vector<InputFile>& files);

/// Notes that `path` is read, into every record alive (any thread's: a reader may run on a
/// worker thread). Cheap when no record is alive.
void note_input_file(const std::string& path);

/// Collects the files noted from its making to its end. Records may nest or overlap: each gets
/// every note, so a record holds at least the files its own work read.
class InputFileRecord {
 public:
  InputFileRecord();
  ~InputFileRecord();
  InputFileRecord(const InputFileRecord&) = delete;
  InputFileRecord& operator=(const InputFileRecord&) = delete;
  /// The files noted so far, each once, in the order first noted.
  std::vector<InputFile> files() const;

 private:
  friend void note_input_file(const std::string& path);
  std::vector<InputFile> m_files;
};

}  // namespace splat
