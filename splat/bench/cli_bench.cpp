/// `splat bench warp`: splat's warp against the peers on the same input and homography, in one
/// run: `oiiotool --warp` (OpenImageIO, Lanczos-3 scaled by the Jacobian) and ImageMagick's
/// `convert -distort Perspective` (EWA, Robidoux). The job is a 2048x2048 output of a plane
/// receding towards a horizon just above the frame. Every tool reads and writes 8-bit PNG and
/// filters the stored values (splat with --colorspace linear, as the peers do), so the PSNRs
/// against `supersample:n=16` compare like with like. Each command runs --runs times,
/// interleaved round by round; the median wall time is reported, and ratios to the peers.

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <thread>

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/geometry/homography.hpp"
#include "core/image/image_io.hpp"
#include "core/measure/metrics.hpp"
#include "core/texture/procedural.hpp"
#include "splat/app/commands.hpp"
#include "splat/bench/bench_render.hpp"
#include "splat/bench/bench_start.hpp"

namespace splat {

namespace fs = std::filesystem;

namespace {

struct BenchOptions {
  int size = 2048;
  int runs = 3;
  int reference_n = 16;
  std::string dir = "out/bench-warp";
  std::string texture = "zoneplate";
  std::string json;
  std::vector<std::string> filters = {"jsinc", "jsinc-aniso", "jinc", "ewa", "trilinear", "oiio"};
  bool peers = true;
};

struct Contender {
  std::string tool, filter, command, output;
  std::vector<double> seconds;
  double median = 0, psnr = 0;
};

std::string quote(const std::string& s) {
  return "'" + s + "'";
}

double run_timed(const std::string& command, const std::string& log) {
  Stopwatch clock;
  const int status = std::system((command + " >>" + quote(log) + " 2>&1").c_str());
  const double seconds = clock.seconds();
  if (status != 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    input_error(log, "benchmark command failed (see the log): {}", command);
  return seconds;
}

std::string self_path() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("splat") : p.string();
}

int run_bench(const BenchOptions& o) {
  if (o.size < 64 || o.size > 8192) usage_error("--size", "size {} is outside 64 .. 8192", o.size);
  if (o.runs < 1 || o.runs > 50) usage_error("--runs", "runs {} is outside 1 .. 50", o.runs);
  fs::create_directories(o.dir);
  const std::string dir = fs::absolute(o.dir).string();
  const std::string log = dir + "/bench.log";
  fs::remove(log);
  const int n = o.size;
  const std::string input = dir + "/input.png";
  {
    WriteOptions wo;
    wo.channels = 3;
    wo.colorspace = ColorSpace::linear;  // the procedural values are the stored values
    write_image(input, make_procedural(fmt::format("{}:size=[{},{}]", o.texture, n, n), "--texture"), wo);
  }
  // The input's corners land on a trapezoid: its far edge on the top row, a quarter of the width
  // wide, its near edge wider than the frame. The horizon lies just above the frame.
  const std::array<Vec2, 4> in_corners = {Vec2(0, 0), Vec2(n, 0), Vec2(n, n), Vec2(0, n)};
  const std::array<Vec2, 4> out_corners = {Vec2(0.375 * n, 0), Vec2(0.625 * n, 0), Vec2(1.25 * n, n),
                                           Vec2(-0.25 * n, n)};
  std::string corners, pairs;
  for (int i = 0; i < 4; ++i) {
    corners += fmt::format("{}{},{}", i ? " " : "", out_corners[i].x(), out_corners[i].y());
    pairs += fmt::format("{}{},{} {},{}", i ? "  " : "", in_corners[i].x(), in_corners[i].y(),
                         out_corners[i].x(), out_corners[i].y());
  }
  // oiiotool --warp takes the forward (input -> output) matrix in row-vector layout: H^T.
  const Homography forward = Homography::fit(in_corners, out_corners, "bench");
  std::string oiio_matrix;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      oiio_matrix += fmt::format("{}{:.17g}", r || c ? "," : "", forward.matrix()(c, r));

  const std::string self = quote(self_path());
  std::vector<Contender> contenders;
  for (const std::string& f : o.filters) {
    const std::string out = dir + "/splat-" + f + ".png";
    contenders.push_back({"splat", f,
                          fmt::format("{} warp {} {} --corners {} --colorspace linear --filter {}", self,
                                      quote(input), quote(out), quote(corners), quote(f)),
                          out});
  }
  if (o.peers) {
    const std::string im = dir + "/imagemagick.png", oi = dir + "/oiiotool.png";
    contenders.push_back(
        {"ImageMagick", "-distort Perspective (EWA, Robidoux)",
         fmt::format("/usr/bin/convert {} -virtual-pixel black -define distort:viewport={}x{}+0+0 "
                     "-distort Perspective {} {}",
                     quote(input), n, n, quote(pairs), quote(im)),
         im});
    contenders.push_back({"oiiotool", "--warp (lanczos3)",
                          fmt::format("oiiotool {} --warp {} -o {}", quote(input), oiio_matrix, quote(oi)),
                          oi});
  }

  std::cerr << fmt::format("bench warp: {}x{} {} on a plane to the horizon, {} run(s) each; log: {}\n", n, n,
                           o.texture, o.runs, log);
  for (int r = 0; r < o.runs; ++r)
    for (Contender& c : contenders) {
      c.seconds.push_back(run_timed(c.command, log));
      std::cerr << fmt::format("  run {}: {:<12} {:<38} {:7.3f} s\n", r + 1, c.tool, c.filter,
                               c.seconds.back());
    }

  const std::string ref_path = dir + "/reference.exr";
  const std::string ref_spec = fmt::format("supersample:n={}", o.reference_n);
  const double ref_seconds =
      run_timed(fmt::format("{} warp {} {} --corners {} --colorspace linear --filter {}", self, quote(input),
                            quote(ref_path), quote(corners), ref_spec),
                log);
  const Image reference = read_image(ref_path, ColorSpace::linear).image;
  for (Contender& c : contenders) {
    std::vector<double> s = c.seconds;
    std::sort(s.begin(), s.end());
    c.median = s[s.size() / 2];
    c.psnr = psnr(read_image(c.output, ColorSpace::linear).image, reference);
  }

  auto median_of = [&](const std::string& tool) {
    for (const Contender& c : contenders)
      if (c.tool == tool) return c.median;
    return 0.0;
  };
  const double im = median_of("ImageMagick"), oi = median_of("oiiotool");
  std::cout << fmt::format(
      "| tool | filter | wall time (s, median of {}) | vs ImageMagick | vs oiiotool | PSNR vs {} (dB) |\n",
      o.runs, ref_spec);
  std::cout << "|---|---|---:|---:|---:|---:|\n";
  nlohmann::json rows = nlohmann::json::array();
  for (const Contender& c : contenders) {
    std::cout << fmt::format("| {} | {} | {:.3f} | {} | {} | {:.2f} |\n", c.tool, c.filter, c.median,
                             im > 0 ? fmt::format("{:.2f}x", c.median / im) : "-",
                             oi > 0 ? fmt::format("{:.2f}x", c.median / oi) : "-", c.psnr);
    rows.push_back({{"tool", c.tool},
                    {"filter", c.filter},
                    {"seconds", c.seconds},
                    {"median", c.median},
                    {"psnr", c.psnr},
                    {"command", c.command}});
  }
  // The radial kernel's cost against the separable one whose axes it shares (its goal: <= 3x).
  double aniso = 0, jinc = 0;
  for (const Contender& c : contenders) {
    if (c.tool == "splat" && c.filter == "jsinc-aniso") aniso = c.median;
    if (c.tool == "splat" && c.filter == "jinc") jinc = c.median;
  }
  if (aniso > 0 && jinc > 0) std::cout << fmt::format("\njinc / jsinc-aniso: {:.2f}x\n", jinc / aniso);
  std::cout << fmt::format(
      "\nreference {} took {:.1f} s. Ratios are wall time over the peer's, all on {} cores.\n", ref_spec,
      ref_seconds, std::thread::hardware_concurrency());
  if (!o.json.empty()) {
    nlohmann::json j = {{"size", n},
                        {"texture", o.texture},
                        {"runs", o.runs},
                        {"reference", ref_spec},
                        {"reference_seconds", ref_seconds},
                        {"corners", corners},
                        {"results", rows}};
    write_file_atomic(o.json, j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  }
  return 0;
}

}  // namespace

Command add_bench_command(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* bench = app.add_subcommand("bench", "benchmarks against peers, timed in one run");
  bench->require_subcommand(1);
  CLI::App* warp =
      bench->add_subcommand("warp", "splat warp vs oiiotool --warp vs ImageMagick -distort Perspective");
  warp->add_option("--size", o->size, "output and input size (square)");
  warp->add_option("--runs", o->runs, "runs of each command (median reported)");
  warp->add_option("--reference-n", o->reference_n, "samples per pixel axis of the reference");
  warp->add_option("--dir", o->dir, "folder for inputs, outputs and the log");
  warp->add_option("--texture", o->texture,
                   "procedural texture of the input (zoneplate, checker, text, ...)");
  warp->add_option("--filters", o->filters, "splat filters to time")->delimiter(',');
  warp->add_option("--json", o->json, "also write the results to this JSON file");
  warp->add_flag("!--no-peers", o->peers, "time splat only");
  auto render = add_bench_render(bench);
  auto start = add_bench_start(bench);
  return [o, warp, render, start] {
    if (warp->parsed()) return run_bench(*o);
    const int code = render();
    return code >= 0 ? code : start();
  };
}

const CommandRegistration registered_bench{70, add_bench_command};

}  // namespace splat
