#pragma once
/// The tool's subcommands. Each `add_*` registers its options on the app and returns the function
/// that runs it once the command line has been parsed; that function returns the exit code.

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace splat {

using Command = std::function<int()>;

Command add_warp_command(CLI::App& app);
Command add_texture_command(CLI::App& app);
Command add_bench_command(CLI::App& app);
Command add_render_command(CLI::App& app);
Command add_reference_command(CLI::App& app);
Command add_compare_command(CLI::App& app);
Command add_study_command(CLI::App& app);
Command add_batch_command(CLI::App& app);
Command add_points_command(CLI::App& app);
Command add_scene_command(CLI::App& app);

/// A command's exit code and, when it failed, its one-line error (without "splat: ").
struct CommandResult {
  int code = 0;
  std::string error;
};
/// Parses and runs one command line (the arguments after the program's name), in this process.
CommandResult run_command_line(const std::vector<std::string>& args);

/// "WxH" with each side in [1, 16384].
std::pair<int, int> parse_size(const std::string& text, const std::string& where);

}  // namespace splat
