#pragma once
/// The tool's subcommands, each in a file of its own that registers it (CommandRegistration), and
/// the command line that runs them: the executable's main(), `splat batch` and the Python
/// module's run() call run_command_line.

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace splat {

using Command = std::function<int()>;
/// Registers a subcommand's options on the app and returns the function that runs it.
using CommandAdder = Command (*)(CLI::App& app);

/// Each subcommand's file registers itself with one of these at namespace scope, e.g.
///   const CommandRegistration registered{10, add_render_command};
/// and run_command_line adds every registered subcommand in `order` (their order in --help).
struct CommandRegistration {
  CommandRegistration(int order, CommandAdder add);
};

/// The registered subcommands' adders, by order.
std::vector<CommandAdder> registered_commands();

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
