#include "core/base/warnings.hpp"

#include <iostream>
#include <mutex>
#include <set>

namespace splat {

void warn(const std::string& where, const std::string& what) {
  static std::mutex mutex;
  static std::set<std::string> said;
  const std::string line = "splat: " + (where.empty() ? what : where + ": " + what);
  std::lock_guard lock(mutex);
  if (said.insert(line).second) std::cerr << line << "\n";
}

}  // namespace splat
