/// splat: forward and backward texture mapping with Jacobian-scaled filters.
/// Errors are one line on stderr; exit code 1 for bad input, 2 for bad usage.

#include <cstdio>
#include <iostream>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/filter_registry.hpp"
#include "splat/app/commands.hpp"
#include "splat/version.hpp"

int main(int argc, char** argv) {
  splat::remove_temporaries_on_signals();
  CLI::App app{
      "splat: texture mapping by forward splatting and backward resampling with Jacobian-scaled filters"};
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", "splat " + std::string(splat::version()));
  bool list_filters = false;
  app.add_flag("--list-filters", list_filters, "list the filters with their parameters and defaults");
  bool filter_table = false;
  app.add_flag("--filter-table", filter_table, "the same as the Markdown table of docs/filters.md");

  std::vector<std::pair<CLI::App*, splat::Command>> commands;
  auto add = [&](splat::Command (*adder)(CLI::App&)) {
    const size_t before = app.get_subcommands({}).size();
    splat::Command run = adder(app);
    commands.emplace_back(app.get_subcommands({})[before], std::move(run));
  };
  add(splat::add_render_command);
  add(splat::add_warp_command);
  add(splat::add_texture_command);
  add(splat::add_reference_command);
  add(splat::add_compare_command);
  add(splat::add_study_command);
  add(splat::add_bench_command);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "splat: %s (see --help)\n", e.what());
    return 2;
  }

  try {
    if (list_filters) {
      std::cout << splat::filter_registry().describe();
      return 0;
    }
    if (filter_table) {
      std::cout << splat::filter_table_markdown();
      return 0;
    }
    for (auto& [sub, run] : commands)
      if (sub->parsed()) return run();
    std::cout << app.help();
    return 2;
  } catch (const splat::UsageError& e) {
    std::fprintf(stderr, "splat: %s\n", e.what());
    return 2;
  } catch (const splat::InputError& e) {
    std::fprintf(stderr, "splat: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "splat: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    // Nothing should reach here (bad input is an InputError where it is found); if something
    // does, it is still one line and exit 1, never a crash.
    std::fprintf(stderr, "splat: %s\n", e.what());
    return 1;
  }
}
