/// The command line (commands.hpp): the registered subcommands parsed by CLI11 and run, every
/// error one line with its exit code (1 bad input, 2 bad usage).

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/base/suggest.hpp"
#include "core/filters/filter_registry.hpp"
#include "splat/app/commands.hpp"
#include "splat/version.hpp"

namespace {

// For an argument CLI11 did not expect (a misspelt subcommand or option): the nearest name the
// command line has at that point, as ", did you mean '...'?" (core/base/suggest.hpp).
std::string suggestion(CLI::App& app, const CLI::ParseError& e) {
  const std::string what = e.what();
  const std::string marker = "not expected: ";
  const size_t at = what.find(marker);
  if (at == std::string::npos) return "";
  CLI::App* scope = &app;
  for (CLI::App* sub : app.get_subcommands({}))
    if (sub->parsed()) scope = sub;
  for (CLI::App* sub : scope->get_subcommands({}))  // a study's own subcommands
    if (sub->parsed()) scope = sub;
  std::vector<std::string> options, subcommands;
  for (const CLI::Option* o : scope->get_options())
    for (const std::string& n : o->get_lnames()) options.push_back("--" + n);
  for (const CLI::App* sub : scope->get_subcommands({})) subcommands.push_back(sub->get_name());
  // CLI11 lists the unexpected arguments (in no useful order): the first that is near a name.
  std::istringstream words(what.substr(at + marker.size()));
  for (std::string word; words >> word;) {
    if (const size_t eq = word.find('='); eq != std::string::npos) word.resize(eq);
    const std::string s = splat::did_you_mean(word, word.rfind("-", 0) == 0 ? options : subcommands);
    if (!s.empty()) return s;
  }
  return "";
}

}  // namespace

namespace splat {

namespace {

std::vector<std::pair<int, CommandAdder>>& registry() {
  static std::vector<std::pair<int, CommandAdder>> commands;
  return commands;
}

}  // namespace

CommandRegistration::CommandRegistration(int order, CommandAdder add) {
  registry().emplace_back(order, add);
}

std::vector<CommandAdder> registered_commands() {
  std::vector<std::pair<int, CommandAdder>> sorted = registry();
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<CommandAdder> adders;
  for (const auto& [order, add] : sorted) adders.push_back(add);
  return adders;
}

CommandResult run_command_line(const std::vector<std::string>& args) {
  CLI::App app{
      "splat: texture mapping by forward splatting and backward resampling with Jacobian-scaled filters"};
  app.require_subcommand(0, 1);
  // Every option's --help line shows its default (the value it holds before parsing).
  app.option_defaults()->always_capture_default();
  app.set_version_flag("--version", "splat " + std::string(splat::version()));
  bool list_filters = false;
  app.add_flag("--list-filters", list_filters, "list the filters with their parameters and defaults");
  bool filter_table = false;
  app.add_flag("--filter-table", filter_table, "the same as the Markdown table of docs/filters.md");

  std::vector<std::pair<CLI::App*, splat::Command>> commands;
  auto add = [&](splat::CommandAdder adder) {
    const size_t before = app.get_subcommands({}).size();
    splat::Command run = adder(app);
    commands.emplace_back(app.get_subcommands({})[before], std::move(run));
  };
  for (splat::CommandAdder adder : splat::registered_commands()) add(adder);

  // CLI11 takes the arguments last first.
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp& e) {
    return {app.exit(e), ""};
  } catch (const CLI::CallForAllHelp& e) {
    return {app.exit(e), ""};
  } catch (const CLI::CallForVersion& e) {
    return {app.exit(e), ""};
  } catch (const CLI::ParseError& e) {
    return {2, fmt::format("{}{} (see --help)", e.what(), suggestion(app, e))};
  }

  try {
    if (list_filters) {
      std::cout << splat::filter_registry().describe();
      return {0, ""};
    }
    if (filter_table) {
      std::cout << splat::filter_table_markdown();
      return {0, ""};
    }
    for (auto& [sub, run] : commands)
      if (sub->parsed()) return {run(), ""};
    std::cout << app.help();
    return {2, ""};
  } catch (const splat::UsageError& e) {
    return {2, e.what()};
  } catch (const splat::InputError& e) {
    return {1, e.what()};
  } catch (const std::bad_alloc&) {
    return {1, "out of memory"};
  } catch (const std::exception& e) {
    // Nothing should reach here (bad input is an InputError where it is found); if something
    // does, it is still one line and exit 1, never a crash.
    return {1, e.what()};
  }
}

}  // namespace splat
