/// `splat bench warp`: placeholder, filled in below.
#include "commands.hpp"
namespace splat {
Command add_bench_command(CLI::App& app) {
  app.add_subcommand("bench", "benchmarks against peers");
  return [] { return 0; };
}
}  // namespace splat
