/// splat: forward and backward texture mapping with Jacobian-scaled filters.
/// Errors are one line on stderr; exit code 1 for bad input, 2 for bad usage. The command line is
/// parsed and run by run_command_line (command_line.cpp), which `splat batch` calls once a job.

#include <cstdio>
#include <string>
#include <vector>

#include "core/base/files.hpp"
#include "splat/app/commands.hpp"

int main(int argc, char** argv) {
  splat::remove_temporaries_on_signals();
  const splat::CommandResult r = splat::run_command_line(std::vector<std::string>(argv + 1, argv + argc));
  if (!r.error.empty()) std::fprintf(stderr, "splat: %s\n", r.error.c_str());
  return r.code;
}
