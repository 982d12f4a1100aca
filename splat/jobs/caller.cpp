#include "splat/jobs/caller.hpp"

#include <algorithm>

namespace splat {

std::string option_name(Caller caller, std::string_view name) {
  std::string s(name);
  if (caller == Caller::command_line) return "--" + s;
  std::replace(s.begin(), s.end(), '-', '_');
  return s;
}

}  // namespace splat
