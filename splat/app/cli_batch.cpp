/// `splat batch JOBS.jsonl`: many commands in one process, one a line, each a JSON array of a
/// command line's arguments (["render", "scenes/a.json", "-o", "a.png"]). A process pays its
/// start once, not per job, and the texture pyramids and kernel tables a job builds are built
/// again for the next. Each job runs as the command line would (its own output, its files), then
/// one result line goes to stdout: {"job": N, "line": L, "exit": CODE, "seconds": S} with
/// "error" when it failed. A failing job does not stop the others; the batch exits 1 if any did.

#include <filesystem>
#include <fstream>
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/base/progress.hpp"
#include "splat/app/commands.hpp"

namespace splat {

namespace {

struct BatchOptions {
  std::string jobs;
  bool quiet = false;
};

struct Job {
  int line = 0;
  std::vector<std::string> args;
};

std::vector<Job> read_jobs(const std::string& path) {
  require_readable_file(path);
  std::ifstream in(path);
  std::vector<Job> jobs;
  std::string text;
  for (int n = 1; std::getline(in, text); ++n) {
    if (text.find_first_not_of(" \t\r") == std::string::npos || text[text.find_first_not_of(" \t")] == '#')
      continue;
    const std::string where = fmt::format("{}:{}", path, n);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
      input_error(where, "not JSON: {}", e.what());
    }
    if (!j.is_array() || j.empty())
      input_error(
          where,
          "a job is a JSON array of a command's arguments, e.g. [\"render\", \"a.json\", \"-o\", \"a.png\"]");
    Job job{n, {}};
    for (const auto& a : j) {
      if (!a.is_string() && !a.is_number())
        input_error(where, "argument {} is neither a string nor a number", a.dump());
      job.args.push_back(a.is_string() ? a.get<std::string>() : a.dump());
    }
    if (job.args[0] == "batch") input_error(where, "a batch job cannot be another batch");
    jobs.push_back(std::move(job));
  }
  if (jobs.empty()) input_error(path, "holds no jobs");
  return jobs;
}

int run_batch(const BatchOptions& o) {
  const std::vector<Job> jobs = read_jobs(o.jobs);
  Stopwatch total;
  int failed = 0;
  for (size_t k = 0; k < jobs.size(); ++k) {
    const Job& job = jobs[k];
    if (!o.quiet)
      std::cerr << fmt::format("batch: job {}/{} (line {}): {}, {:.1f} s so far\n", k + 1, jobs.size(),
                               job.line, job.args[0], total.seconds());
    Stopwatch clock;
    const CommandResult r = run_command_line(job.args);
    nlohmann::json line = {
        {"job", k + 1}, {"line", job.line}, {"exit", r.code}, {"seconds", clock.seconds()}};
    if (r.code != 0) {
      ++failed;
      line["error"] = r.error;
      std::cerr << fmt::format("splat: {}:{}: {}\n", o.jobs, job.line, r.error);
    }
    std::cout << line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << std::endl;
  }
  if (!o.quiet)
    std::cerr << fmt::format("batch: {} jobs in {:.2f} s, {} failed\n", jobs.size(), total.seconds(), failed);
  return failed ? 1 : 0;
}

}  // namespace

Command add_batch_command(CLI::App& app) {
  auto o = std::make_shared<BatchOptions>();
  CLI::App* sub =
      app.add_subcommand("batch", "run many commands in one process: one JSON array of arguments a line");
  sub->add_option("jobs", o->jobs,
                  "JOBS.jsonl: one job a line, e.g. [\"render\", \"scenes/a.json\", \"-o\", \"a.png\"]")
      ->required();
  sub->add_flag("--quiet", o->quiet, "no progress lines on stderr");
  return [o] { return run_batch(*o); };
}

const CommandRegistration registered_batch{80, add_batch_command};

}  // namespace splat
