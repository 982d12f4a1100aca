#pragma once
/// Small file helpers: atomic text writes (temporary name, then rename) and wall-clock timing.

#include <chrono>
#include <string>

namespace splat {

/// An InputError naming `path` unless it is a readable regular file: "no such file", "is a
/// folder, not a file", "cannot be read".
void require_readable_file(const std::string& path);

/// The path's extension in lower case, with its dot (".glb"); "" if it has none.
std::string lower_extension(const std::string& path);

/// ASCII letters in lower case.
std::string lower_case(std::string s);

/// A unique temporary name in the folder of `dest` that keeps its extension (OIIO picks a format
/// by it): "dir/.name.tmpPID-N.ext". An InputError if the folder does not exist.
std::string temporary_path_beside(const std::string& dest);

/// On SIGINT, SIGTERM or SIGHUP, removes every temporary file made by temporary_path_beside
/// before the process ends as the signal would end it: a render stopped midway leaves nothing.
/// (SIGKILL cannot be caught; its leftovers are hidden dot files, never a half-written output.)
void remove_temporaries_on_signals();

/// Renames `tmp` to `dest`; on failure removes `tmp` and throws an InputError naming `dest`.
void move_into_place(const std::string& tmp, const std::string& dest);

/// Writes `content` to `path` through a temporary file in the same folder; an InputError names
/// the path if it cannot.
void write_file_atomic(const std::string& path, const std::string& content);

class Stopwatch {
 public:
  Stopwatch() : m_start(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
  }

 private:
  std::chrono::steady_clock::time_point m_start;
};

}  // namespace splat
