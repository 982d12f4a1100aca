#include "splat/bench/bench_start.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/base/error.hpp"
#include "core/base/files.hpp"

extern char** environ;

namespace splat {

namespace fs = std::filesystem;

namespace {

struct StartOptions {
  int runs = 10;
  std::string dir = "out/bench-start";
  std::string json;
};

struct Case {
  std::string name;
  std::vector<std::string> argv;
  std::vector<double> seconds;
  std::vector<double> rss_mb;
};

// One run of `argv` with its output to /dev/null: wall seconds and peak RSS (MB).
std::pair<double, double> run_once(const std::vector<std::string>& argv) {
  std::vector<char*> cargv;
  for (const std::string& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  Stopwatch clock;
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, cargv[0], &fa, nullptr, cargv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (spawned != 0) input_error(argv[0], "cannot start it");
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  const double wall = clock.seconds();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::string cmd;
    for (const std::string& a : argv) cmd += a + " ";
    input_error(argv[0], "benchmark command failed: {}", cmd);
  }
  return {wall, usage.ru_maxrss / 1024.0};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

bool on_path(const std::string& tool) {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "";
  for (size_t i = 0; i <= dirs.size();) {
    const size_t j = std::min(dirs.find(':', i), dirs.size());
    std::error_code ec;
    if (fs::exists(fs::path(dirs.substr(i, j - i)) / tool, ec)) return true;
    i = j + 1;
  }
  return false;
}

int run_bench_start(const StartOptions& o) {
  fs::create_directories(o.dir);
  std::error_code ec;
  const std::string self = fs::read_symlink("/proc/self/exe", ec).string();
  const std::string root = fs::path(self).parent_path().parent_path().parent_path().string();
  std::string scene = (fs::path(root) / "scenes/plane-checker.json").string();
  if (!fs::exists(scene, ec)) scene = "scenes/plane-checker.json";
  auto render = [&](const std::string& filter, const std::string& out) {
    return std::vector<std::string>{self,    "render",           scene,      "--set", "camera.width=64",
                                    "--set", "camera.height=48", "--filter", filter,  "--quiet",
                                    "-o",    o.dir + "/" + out};
  };
  std::vector<Case> cases = {
      {"splat --version", {self, "--version"}},
      {"splat --help", {self, "--help"}},
      {"splat render 64x48 (jsinc, PNG)", render("jsinc", "jsinc.png")},
      {"splat render 64x48 (oiio filter: loads OpenImageIO)", render("oiio", "oiio.png")}};
  // ImageMagick's convert is /usr/bin/convert (a `convert` earlier on PATH may be another tool).
  if (fs::exists("/usr/bin/convert", ec))
    cases.push_back({"ImageMagick convert -version", {"/usr/bin/convert", "-version"}});
  if (on_path("oiiotool")) cases.push_back({"oiiotool --version", {"oiiotool", "--version"}});
  for (int r = 0; r < o.runs; ++r)
    for (Case& c : cases) {
      const auto [seconds, rss] = run_once(c.argv);
      c.seconds.push_back(seconds);
      c.rss_mb.push_back(rss);
    }
  const double magick = cases.size() > 4 ? median(cases[4].seconds) : 0;
  std::cout << fmt::format("start-up cost, median of {} interleaved runs, peak RSS\n\n", o.runs);
  std::cout
      << "| command | median s | min s | max s | peak RSS MB | vs ImageMagick |\n|---|---|---|---|---|---|\n";
  nlohmann::json rows = nlohmann::json::array();
  for (const Case& c : cases) {
    const double m = median(c.seconds), peak = *std::max_element(c.rss_mb.begin(), c.rss_mb.end());
    std::cout << fmt::format("| {} | {:.3f} | {:.3f} | {:.3f} | {:.1f} | {} |\n", c.name, m,
                             *std::min_element(c.seconds.begin(), c.seconds.end()),
                             *std::max_element(c.seconds.begin(), c.seconds.end()), peak,
                             magick > 0 ? fmt::format("{:.2f}x", m / magick) : "-");
    rows.push_back({{"command", c.name}, {"median_s", m}, {"seconds", c.seconds}, {"peak_rss_mb", peak}});
  }
  const double version = median(cases[0].seconds);
  const double version_rss = *std::max_element(cases[0].rss_mb.begin(), cases[0].rss_mb.end());
  std::cout << fmt::format("\ngoal `splat --version` <= 0.05 s and <= 20 MB: {:.3f} s, {:.1f} MB: {}\n",
                           version, version_rss, version <= 0.05 && version_rss <= 20 ? "met" : "NOT met");
  if (!o.json.empty())
    write_file_atomic(o.json, nlohmann::json{{"runs", o.runs}, {"results", rows}}.dump(2) + "\n");
  return 0;
}

}  // namespace

std::function<int()> add_bench_start(CLI::App* bench) {
  auto o = std::make_shared<StartOptions>();
  CLI::App* sub = bench->add_subcommand(
      "start", "start-up cost: splat --version, --help, a tiny render vs ImageMagick and oiiotool");
  sub->add_option("--runs", o->runs, "runs of each command (median reported)")->check(CLI::Range(1, 100));
  sub->add_option("--dir", o->dir, "folder for the renders");
  sub->add_option("--json", o->json, "also write the results to this JSON file");
  return [o, sub] { return sub->parsed() ? run_bench_start(*o) : -1; };
}

}  // namespace splat
