#include "splat/bench/bench_render.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <tbb/parallel_for.h>
#include <nlohmann/json.hpp>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/base/parallel.hpp"
#include "core/filters/filter_registry.hpp"
#include "core/filters/kernels.hpp"
#include "core/texture/procedural.hpp"
#include "mesh/io/point_cloud.hpp"
#include "splat/gaussians/composite_affine.hpp"
#include "splat/render/interior_agreement.hpp"
#include "splat/render/render_scene.hpp"
#include "splat/scene/scene.hpp"

extern char** environ;

namespace splat {

namespace fs = std::filesystem;

namespace {

struct BenchRenderOptions {
  std::string dir = "out/bench-render", json;
  std::string baseline;  ///< another build's splat, for the splatter's figures before and after
  int runs = 3;
  bool quick = false;
  std::string capture;    ///< a Gaussian capture whose table is measured too, from its own camera
  int capture_index = 0;  ///< which of its cameras.json
};

struct Run {
  nlohmann::json stats;
  double wall = 0;
  long max_rss_kb = 0;
};

std::string self_path() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("splat") : p.string();
}

// A case run by another build's executable: its arguments after "exe:PATH".
std::vector<std::string> with_exe(const std::string& exe, std::vector<std::string> args) {
  args.insert(args.begin(), "exe:" + exe);
  return args;
}

// A case whose stages take turns (SPLAT_STAGES=serial): its `splat` seconds are the splatter's
// alone, not shared with the next wave's sampling.
std::vector<std::string> serial(std::vector<std::string> args) {
  args.insert(args.begin(), "stages:serial");
  return args;
}

// Runs `splat ARGS --stats-json FILE --quiet` as a child (this build, or the one of a leading
// "exe:PATH"; with "stages:serial", SPLAT_STAGES=serial), with its wall time and peak RSS.
Run run_splat(const std::vector<std::string>& args, const std::string& dir, const std::string& log) {
  static int counter = 0;
  const std::string stats = fmt::format("{}/stats-{}.json", dir, counter++);
  std::vector<std::string> argv = {self_path()};
  auto first = args.begin();
  std::vector<std::string> env_strings;
  for (char** e = environ; *e; ++e) env_strings.emplace_back(*e);
  for (; first != args.end(); ++first) {
    if (first->starts_with("exe:"))
      argv[0] = first->substr(4);
    else if (*first == "stages:serial")
      env_strings.push_back("SPLAT_STAGES=serial");
    else
      break;
  }
  std::vector<char*> envp;
  for (std::string& e : env_strings) envp.push_back(e.data());
  envp.push_back(nullptr);
  argv.insert(argv.end(), first, args.end());
  for (const char* a : {"--stats-json", stats.c_str(), "--quiet"}) argv.push_back(a);
  std::vector<char*> cargv;
  for (std::string& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  Stopwatch clock;
  pid_t pid = 0;
  if (posix_spawn(&pid, cargv[0], &fa, nullptr, cargv.data(), envp.data()) != 0)
    input_error(log, "cannot start {}", argv[0]);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  Run r;
  r.wall = clock.seconds();
  posix_spawn_file_actions_destroy(&fa);
  std::string cmd;
  for (const std::string& a : argv) cmd += a + " ";
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) input_error(log, "benchmark command failed: {}", cmd);
  r.max_rss_kb = usage.ru_maxrss;
  std::ifstream in(stats);
  r.stats = nlohmann::json::parse(in);
  return r;
}

// For each case, the run with the median of `key` (a seconds entry) over `runs` runs. The cases
// take turns, run by run, so a machine that speeds up or slows down over the minutes (a shared
// virtual machine's does, by 20% and more) moves every case of a ratio alike.
std::vector<Run> median_runs(const std::vector<std::vector<std::string>>& cases, const std::string& key,
                             int runs, const std::string& dir, const std::string& log) {
  std::vector<std::vector<Run>> all(cases.size());
  for (int i = 0; i < runs; ++i)
    for (size_t c = 0; c < cases.size(); ++c) all[c].push_back(run_splat(cases[c], dir, log));
  std::vector<Run> median;
  for (std::vector<Run>& r : all) {
    std::sort(r.begin(), r.end(), [&](const Run& a, const Run& b) {
      return a.stats["seconds"][key].get<double>() < b.stats["seconds"][key].get<double>();
    });
    median.push_back(r[r.size() / 2]);
  }
  return median;
}

Run median_run(const std::vector<std::string>& args, const std::string& key, int runs, const std::string& dir,
               const std::string& log) {
  return median_runs({args}, key, runs, dir, log)[0];
}

double seconds(const Run& r, const std::string& key) {
  return r.stats["seconds"][key].get<double>();
}

// Least-squares slope of log(y) against log(x).
double exponent(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0, my = 0;
  for (size_t i = 0; i < x.size(); ++i) mx += std::log(x[i]), my += std::log(y[i]);
  mx /= x.size(), my /= y.size();
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double dx = std::log(x[i]) - mx;
    sxy += dx * (std::log(y[i]) - my), sxx += dx * dx;
  }
  return sxy / sxx;
}

// Backward lookups per second per thread, one thread, on the same scene and pixels, over the
// filter stage (the lookups alone: the output image is faulted in before it). The renders run in
// this process, the filters taking turns render by render: this virtual machine's speed changes
// within seconds, and child processes a few seconds apart gave one binary ratios from 3.5x to
// 5.1x. Each filter's best round is reported (noise only adds time), with the ratio of the
// medians and the lowest and highest ratio between renders of one round.
nlohmann::json bench_lookups(const std::string& scenes, int size, int rounds) {
  const std::vector<std::string> filters = {"oiio", "oiio:mip=trilinear,interp=bilinear", "jsinc",
                                            "trilinear", "ewa"};
  std::vector<std::vector<double>> filter_seconds(filters.size());
  std::vector<double> valid(filters.size());
  const Scene plane = load_scene(scenes + "/plane-zoneplate.json", {fmt::format("camera.width={}", size),
                                                                    fmt::format("camera.height={}", size)});
  for (int round = 0; round < rounds; ++round)
    for (size_t fi = 0; fi < filters.size(); ++fi) {
      SceneRenderOptions ro;
      ro.filter_spec = filters[fi];
      ro.filter_where = "bench render";
      ro.threads = 1;
      ro.quiet = true;
      const SceneRender r = render_scene(plane, Mapping::backward, ro);
      filter_seconds[fi].push_back(r.stats["seconds"]["filter"].get<double>());
      // The lookups the filter made: not the background's pixels (the plane leaves the top of
      // the view, 392,192 pixels at 1024^2, where only the map is asked).
      const auto& fs = r.stats["filter_stats"];
      valid[fi] = fs["lookups"].get<double>() - fs["invalid"].get<double>() - fs["background"].get<double>();
    }
  // The peer of each filter: OIIO in the same mode (trilinear), else OIIO's anisotropic filter.
  auto peer_of = [&](size_t fi) -> size_t {
    if (filters[fi].rfind("oiio", 0) == 0) return fi;
    return filters[fi] == "trilinear" ? 1 : 0;
  };
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  auto best = [&](size_t i) { return *std::min_element(filter_seconds[i].begin(), filter_seconds[i].end()); };
  std::cout << fmt::format(
      "\n| backward, 1 thread, plane-zoneplate {}^2, {} rounds | lookups/s, best round "
      "| vs OIIO (same mode), best rounds | medians | ratio in each round, lowest / "
      "highest |\n|---|---:|---:|---:|---:|\n",
      size, rounds);
  nlohmann::json lookups;
  for (size_t fi = 0; fi < filters.size(); ++fi) {
    const size_t peer = peer_of(fi);
    const double rate = valid[fi] / best(fi), peer_rate = valid[peer] / best(peer);
    const double median_ratio =
        (valid[fi] / median(filter_seconds[fi])) / (valid[peer] / median(filter_seconds[peer]));
    std::vector<double> per_round;
    for (int round = 0; round < rounds; ++round)
      per_round.push_back((valid[fi] / filter_seconds[fi][round]) /
                          (valid[peer] / filter_seconds[peer][round]));
    const auto [low, high] = std::minmax_element(per_round.begin(), per_round.end());
    std::cout << fmt::format("| `{}` | {:.3g} | {:.2f}x | {:.2f}x | {:.2f}x / {:.2f}x |\n", filters[fi], rate,
                             rate / peer_rate, median_ratio, *low, *high);
    lookups.push_back({{"filter", filters[fi]},
                       {"peer", filters[peer]},
                       {"lookups", valid[fi]},
                       {"lookups_per_second", rate},
                       {"vs_oiio", rate / peer_rate},
                       {"vs_oiio_medians", median_ratio},
                       {"vs_oiio_lowest_round", *low},
                       {"vs_oiio_highest_round", *high}});
  }
  return lookups;
}

// The bare-loop bound of the splatter (the limit this machine allows its splats): the kernel's
// batched evaluations alone, `per_splat` of them a splat (rounded up to whole batches of 8, as
// the splatter evaluates them) at a unit footprint's offsets one pixel apart, on `threads`
// threads, with nothing else: no setup, no offsets through a face map, no sums. Evaluations a
// second; 0 for a kernel without batched evaluations.
double bare_loop_evaluations_per_second(const std::string& spec, double per_splat, int threads) {
  const std::unique_ptr<Filter> filter = make_filter(spec, "bench");
  double rate = 0;
  visit_kernel_filter(*filter, [&](const auto& kf) {
    const auto& kernel = kf.kernel();
    using K = std::decay_t<decltype(kernel)>;
    if constexpr (requires(const typename K::Footprint& fp, const float* d, float* w) {
                    kernel.batch_weights(fp, d, d, w, 8);
                  }) {
      const auto fp = kernel.footprint(Mat2::Identity());
      const int k = (static_cast<int>(std::ceil(per_splat)) + 7) / 8 * 8;
      const int side = static_cast<int>(std::ceil(std::sqrt(double(k))));
      std::vector<float> ds(k), dt(k);
      for (int m = 0; m < k; ++m)  // the pixel centers of the support's box, off the splat's center
        ds[m] = static_cast<float>(m % side - side / 2 + 0.3),
        dt[m] = static_cast<float>(m / side - side / 2 - 0.2);
      constexpr int kSplats = 1 << 21;
      std::vector<double> sums(kSplats / 4096, 0.0);
      Stopwatch clock;
      in_arena(threads, [&] {
        tbb::parallel_for(0, static_cast<int>(sums.size()), [&](int chunk) {
          alignas(32) float w[4096];
          double sum = 0;
          for (int i = 0; i < 4096; ++i) {
            kernel.batch_weights(fp, ds.data(), dt.data(), w, k);
            sum += w[i % k];  // a use of the weights, so the loop is not optimized away
          }
          sums[chunk] = sum;
        });
      });
      const double seconds = clock.seconds();
      double total = 0;
      for (double v : sums) total += v;
      if (!(total > 0)) throw std::logic_error("bare loop: no weight");
      rate = double(kSplats) * k / seconds;
    }
  });
  return rate;
}

// plane-zoneplate's plane as a cloud of its texture's texels: a surfel at each texel's center,
// its color, the plane's normal and a radius of one texel spacing, so that each surfel's splat
// is its texel's (the same kernel over the same pixels). Returns the scene that renders it.
std::string write_texel_cloud(const std::string& scenes, const std::string& dir, size_t& surfels) {
  const std::string where = scenes + "/plane-zoneplate.json";
  nlohmann::json scene = nlohmann::json::parse(std::ifstream(where));
  const nlohmann::json& object = scene["objects"][0];
  const int n = object["texture"]["size"][0].get<int>();
  const double side = object["mesh"]["size"][0].get<double>(), h = side / n;
  const Image texture = make_procedural(fmt::format("zoneplate:size=[{0},{0}]", n), where);
  PointCloud c;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      // The plane's u runs along +x and v along +z over [0, 1]; texel (i, j) is centred at
      // ((i + 1/2) / n, (j + 1/2) / n).
      c.position.emplace_back((i + 0.5) * h - side / 2, 0, (j + 0.5) * h - side / 2);
      c.normal.emplace_back(0, 1, 0);
      const Rgba& t = texture.at(i, j);
      c.color.emplace_back(t.r, t.g, t.b);
      c.radius.push_back(h);
    }
  surfels = c.size();
  write_point_cloud_ply(dir + "/plane-cloud.ply", c);
  scene["objects"] = nlohmann::json::array({{{"points", {{"file", dir + "/plane-cloud.ply"}}}}});
  write_file_atomic(dir + "/plane-cloud.json", scene.dump(2));
  return dir + "/plane-cloud.json";
}

int run_bench_render(const BenchRenderOptions& o) {
  fs::create_directories(o.dir);
  const std::string dir = fs::absolute(o.dir).string(), log = dir + "/bench.log";
  fs::remove(log);
  const std::string scenes = fs::absolute("scenes").string();
  if (!fs::exists(scenes + "/bunny-text.json"))
    input_error(scenes, "has no bunny-text.json: run `splat bench render` from the repository's folder");
  const int runs = o.quick ? 1 : o.runs;
  const int big = o.quick ? 256 : 1024;
  auto render = [&](const std::string& scene, int size, const std::string& mapping, const std::string& filter,
                    int threads, std::vector<std::string> sets = {}) {
    std::vector<std::string> a = {"render",    scenes + "/" + scene + ".json",
                                  "-o",        dir + "/out.png",
                                  "--mapping", mapping,
                                  "--filter",  filter,
                                  "--threads", std::to_string(threads),
                                  "--set",     fmt::format("camera.width={}", size),
                                  "--set",     fmt::format("camera.height={}", size)};
    for (const std::string& s : sets) a.insert(a.end(), {"--set", s});
    return a;
  };
  nlohmann::json out;
  std::cerr << fmt::format(
      "bench render: {} run(s) per case, medians (lookups: the best of {} rounds); log: {}\n", runs,
      o.quick ? 1 : 2 * runs + 1, log);

  // This build and, with --baseline, another one: the splatter's cases run by both, taking turns
  // run by run, so the figures before and after come from one run of the machine.
  std::vector<std::string> exes = {self_path()};
  if (!o.baseline.empty()) exes.push_back(fs::absolute(o.baseline).string());
  auto build_name = [&](size_t b) { return b == 0 ? std::string("this build") : "baseline " + exes[b]; };

  // 1. The splatter on small splats: plane-zoneplate's minified plane, radius-2 jsinc footprints,
  //    2 threads and 1. Splats in view a second, kernel evaluations a second and a splat; the
  //    bare-loop bound (the same number of evaluations a splat with nothing else,
  //    bare_loop_evaluations_per_second) as splats a second; and the setup a splat: one thread's
  //    time a splat less its evaluations at the bare loop's one-thread rate.
  {
    std::vector<std::vector<std::string>> cases;
    for (const std::string& exe : exes)
      for (int threads : {2, 1})
        cases.push_back(
            with_exe(exe, serial(render("plane-zoneplate", big / 2, "forward", "jsinc:radius=2", threads))));
    const std::vector<Run> runs_of = median_runs(cases, "splat", runs, dir, log);
    auto in_view = [](const Run& r) {
      return r.stats["splats"].get<double>() - r.stats["splats_out_of_view"].get<double>();
    };
    const double per_splat = runs_of[0].stats["kernel_evaluations"].get<double>() / in_view(runs_of[0]);
    const double bare2 = bare_loop_evaluations_per_second("jsinc:radius=2", per_splat, 2),
                 bare1 = bare_loop_evaluations_per_second("jsinc:radius=2", per_splat, 1);
    std::cout << fmt::format(
        "\n| plane-zoneplate {}^2, jsinc:radius=2 | splats in view / s (2 threads) | kernel evaluations / s "
        "| "
        "evaluations a splat | setup ns a splat (1 thread) | 2-thread speed-up | bare-loop bound, splats / s "
        "| "
        "bound / rate |\n|---|---:|---:|---:|---:|---:|---:|---:|\n",
        big / 2);
    nlohmann::json splatter = nlohmann::json::array();
    for (size_t b = 0; b < exes.size(); ++b) {
      const Run& two = runs_of[2 * b];
      const Run& one = runs_of[2 * b + 1];
      const double n = in_view(two), evaluations = two.stats["kernel_evaluations"].get<double>();
      const double rate = n / seconds(two, "splat"), eval_rate = evaluations / seconds(two, "splat");
      const double each = evaluations / n;
      const double setup_ns = 1e9 * (seconds(one, "splat") / n - each / bare1);
      const double bound = bare2 / each;
      const double speedup = seconds(one, "splat") / seconds(two, "splat");
      std::cout << fmt::format("| {} | {:.3g} | {:.3g} | {:.1f} | {:.0f} | {:.2f}x | {:.3g} | {:.2f}x |\n",
                               build_name(b), rate, eval_rate, each, setup_ns, speedup, bound, bound / rate);
      splatter.push_back({{"build", exes[b]},
                          {"splats_in_view_per_second", rate},
                          {"kernel_evaluations_per_second", eval_rate},
                          {"evaluations_per_splat", each},
                          {"setup_ns_per_splat_1_thread", setup_ns},
                          {"speedup_2_threads", speedup},
                          {"bare_loop_splats_per_second", bound},
                          {"bound_over_rate", bound / rate}});
      if (b == 0) {
        const double splats = two.stats["splats"].get<double>();
        out["forward_splats_per_second"] = splats / seconds(two, "splat");
        out["forward_splat_evaluations_per_second"] = eval_rate;
        out["forward_splats_per_second_with_sampling"] =
            splats / (seconds(two, "splat") + seconds(two, "samples"));
        out["forward_splats_in_view_per_second"] = rate;
      }
    }
    std::cout << fmt::format("bare loop: {:.3g} evaluations / s on 2 threads, {:.3g} on 1\n", bare2, bare1);
    out["splatter"] = splatter;
    out["bare_loop_evaluations_per_second"] = {{"threads_2", bare2}, {"thread_1", bare1}};
  }

  // 2. Forward against backward on bunny-text, the same kernel; 3. 2 threads against 1.
  nlohmann::json bunny;
  std::cout << fmt::format(
      "\n| bunny-text {}^2, jsinc:radius=3 | 1 thread (s) | 2 threads (s) | speed-up | peak RSS (MB) |\n"
      "|---|---:|---:|---:|---:|\n",
      big);
  double t2[2] = {0, 0}, own2[2] = {0, 0};  // whole renders, and less the setup they share
  std::vector<std::vector<std::string>> bunny_cases;
  for (const std::string& exe : exes)
    for (const char* mapping : {"backward", "forward"})
      for (int threads : {1, 2})
        bunny_cases.push_back(with_exe(exe, render("bunny-text", big, mapping, "jsinc:radius=3", threads)));
  const std::vector<Run> bunny_runs = median_runs(bunny_cases, "total", runs, dir, log);
  for (int m = 0; m < 2; ++m) {
    const std::string mapping = m ? "forward" : "backward";
    const Run& one = bunny_runs[2 * m];
    const Run& two = bunny_runs[2 * m + 1];
    const double s1 = seconds(one, "total") - seconds(one, "setup"),
                 s2 = seconds(two, "total") - seconds(two, "setup");
    t2[m] = seconds(two, "total"), own2[m] = s2;
    std::cout << fmt::format("| {} (less setup) | {:.3f} | {:.3f} | {:.2f}x | {:.0f} |\n", mapping, s1, s2,
                             s1 / s2, two.max_rss_kb / 1024.0);
    bunny[mapping] = {{"seconds_1_thread", s1},
                      {"seconds_2_threads", s2},
                      {"speedup", s1 / s2},
                      {"total_2_threads", t2[m]},
                      {"peak_rss_bytes", two.max_rss_kb * 1024.0}};
  }
  // The goal's ratio is of whole renders; the setup both share (mesh, texture) moves it most,
  // so the ratio of their own work is printed beside it.
  std::cout << fmt::format("forward / backward (2 threads, whole render): {:.2f}x; less setup: {:.2f}x\n",
                           t2[1] / t2[0], own2[1] / own2[0]);
  for (size_t b = 1; b < exes.size(); ++b) {  // the baseline's figures, in one line
    auto own = [&](const Run& r) { return seconds(r, "total") - seconds(r, "setup"); };
    const Run* r = &bunny_runs[4 * b];
    std::cout << fmt::format(
        "{}: forward / backward (2 threads) {:.2f}x whole, {:.2f}x less setup; speed-up backward {:.2f}x, "
        "forward {:.2f}x; forward peak RSS {:.0f} MB\n",
        build_name(b), seconds(r[3], "total") / seconds(r[1], "total"), own(r[3]) / own(r[1]),
        own(r[0]) / own(r[1]), own(r[2]) / own(r[3]), r[3].max_rss_kb / 1024.0);
  }
  bunny["forward_over_backward"] = t2[1] / t2[0];
  bunny["forward_over_backward_less_setup"] = own2[1] / own2[0];
  out["bunny"] = bunny;

  // The radial kernel's cost: bunny-text backward with jinc against jsinc-aniso, whose axes it
  // shares, and OIIO's TextureSystem, 2 threads, filter stage and whole render.
  {
    const std::vector<std::string> kernels = {"jsinc-aniso", "jinc", "oiio"};
    std::vector<std::vector<std::string>> cases;
    for (const std::string& f : kernels) cases.push_back(render("bunny-text", big, "backward", f, 2));
    const std::vector<Run> k = median_runs(cases, "filter", runs, dir, log);
    std::cout << fmt::format(
        "\n| bunny-text {}^2 backward, 2 threads | filter stage (s) | whole (s) | filter vs jsinc-aniso |\n"
        "|---|---:|---:|---:|\n",
        big);
    nlohmann::json costs;
    for (size_t i = 0; i < kernels.size(); ++i) {
      const double ratio = seconds(k[i], "filter") / seconds(k[0], "filter");
      std::cout << fmt::format("| `{}` | {:.3f} | {:.3f} | {:.2f}x |\n", kernels[i], seconds(k[i], "filter"),
                               seconds(k[i], "total"), ratio);
      costs[kernels[i]] = {{"filter_seconds", seconds(k[i], "filter")},
                           {"total_seconds", seconds(k[i], "total")},
                           {"filter_over_jsinc_aniso", ratio}};
    }
    out["bunny_backward_kernels"] = costs;
  }

  // The grazing ground plane (issue: forward at the cost of backward): a 4096^2 checker to the
  // horizon at big^2, both mappings alternating, and the forward's partition of unity inside.
  {
    // --quick: a 1024^2 texture, so the smoke test stays short.
    const std::vector<std::string> small_texture =
        o.quick ? std::vector<std::string>{"objects.0.texture.size=[1024,1024]"} : std::vector<std::string>{};
    // Every build's two cases in one set, taking turns run by run.
    std::vector<std::vector<std::string>> ground_cases;
    for (const std::string& exe : exes)
      for (const char* mapping : {"backward", "forward"})
        ground_cases.push_back(
            with_exe(exe, render("ground-horizon", big, mapping, "jsinc", 2, small_texture)));
    const std::vector<Run> all_ground = median_runs(ground_cases, "total", runs, dir, log);
    const std::vector<Run> g(all_ground.begin(), all_ground.begin() + 2);
    for (size_t b = 1; b < exes.size(); ++b)
      std::cout << fmt::format("{}: ground-horizon backward {:.3f} s, forward {:.3f} s whole: {:.2f}x\n",
                               build_name(b), seconds(all_ground[2 * b], "total"),
                               seconds(all_ground[2 * b + 1], "total"),
                               seconds(all_ground[2 * b + 1], "total") / seconds(all_ground[2 * b], "total"));
    const nlohmann::json& iw = g[1].stats["interior_weight"];
    const double ratio = seconds(g[1], "total") / seconds(g[0], "total");
    std::cout << fmt::format(
        "ground-horizon {}^2 ({}^2 texture), 2 threads: backward {:.3f} s, forward {:.3f} s whole: {:.2f}x; "
        "interior pixels with weight within 0.05 of 1: {:.2f}% of {}; {} samples, {} by level\n",
        big, o.quick ? 1024 : 4096, seconds(g[0], "total"), seconds(g[1], "total"), ratio,
        100 * iw["within_0.05"].get<double>(), iw["pixels"].get<uint64_t>(),
        g[1].stats["samples"].get<uint64_t>(), g[1].stats["objects"][0]["samples_by_level"].dump());
    out["ground"] = {{"backward_seconds", seconds(g[0], "total")},
                     {"forward_seconds", seconds(g[1], "total")},
                     {"forward_over_backward", ratio},
                     {"interior_weight_within_0.05", iw["within_0.05"]},
                     {"samples", g[1].stats["samples"]}};
  }

  // Forward against backward where forward mapping costs most (docs/forward.md, "Every scale"):
  // the constant-material room (UVs of +-1000), the same room under one wrapped checker, and the
  // close-up of texels 10 to 30 px across (scenes/bench/), at their own 480 x 360 (--quick: a
  // quarter), 2 threads, whole renders, every build's cases taking turns. And the sampling's
  // own rate on bunny-text's textured faces: samples a second of the sampling stage, the stages
  // taking turns so its seconds are its own.
  {
    const std::vector<std::string> own_size =
        o.quick ? std::vector<std::string>{"camera.width=120", "camera.height=90"}
                : std::vector<std::string>{};
    auto at_own_size = [&](const std::string& scene, const std::string& mapping) {
      std::vector<std::string> a = {"render",    scenes + "/bench/" + scene + ".json",
                                    "-o",        dir + "/out.png",
                                    "--mapping", mapping,
                                    "--threads", "2"};
      for (const std::string& s : own_size) a.insert(a.end(), {"--set", s});
      return a;
    };
    const std::vector<std::string> names = {"room", "room-wrapped", "closeup"};
    std::vector<std::vector<std::string>> cases;
    for (const std::string& exe : exes) {
      for (const std::string& n : names)
        for (const char* mapping : {"backward", "forward"})
          cases.push_back(with_exe(exe, at_own_size(n, mapping)));
      cases.push_back(with_exe(exe, serial(render("bunny-text", big, "forward", "jsinc:radius=3", 2))));
    }
    const std::vector<Run> r = median_runs(cases, "total", runs, dir, log);
    const size_t per_build = 2 * names.size() + 1;
    std::cout << "\n| forward / backward, 2 threads, whole render | " << names[0] << " | " << names[1]
              << " | " << names[2] << " | sampling, bunny-text " << big
              << "^2 (samples / s) |\n|---|---:|---:|---:|---:|\n";
    nlohmann::json scales = nlohmann::json::array();
    for (size_t b = 0; b < exes.size(); ++b) {
      const Run* c = &r[per_build * b];
      nlohmann::json row = {{"build", exes[b]}};
      std::string line = "| " + build_name(b);
      for (size_t i = 0; i < names.size(); ++i) {
        const double back = seconds(c[2 * i], "total"), fwd = seconds(c[2 * i + 1], "total");
        line += fmt::format(" | {:.2f}x ({:.3f} / {:.3f} s)", fwd / back, fwd, back);
        row[names[i]] = {
            {"forward_seconds", fwd}, {"backward_seconds", back}, {"forward_over_backward", fwd / back}};
      }
      const Run& sampled = c[2 * names.size()];
      const double rate = sampled.stats["samples"].get<double>() / seconds(sampled, "samples");
      std::cout << line << fmt::format(" | {:.3g} |\n", rate);
      row["bunny_samples_per_second"] = rate;
      scales.push_back(row);
    }
    out["every_scale"] = scales;
  }

  // 4. Growth: backward time against pixels, forward time against texels, three sizes each.
  //    Each series holds the work per unit fixed: the pixel series scales the texture with the
  //    image (a fixed texture would be minified more on a smaller image, and each pixel's
  //    footprint would grow), and the texel series keeps level 0 (the pyramid would change the
  //    number of samples itself). Times are of the stages that scale: raster, output, filter
  //    and shade for pixels; sampling and splatting for texels.
  std::vector<double> px, tb, tx, tf;
  std::vector<std::vector<std::string>> pixel_cases, texel_cases;
  for (int s : {big / 2, big, 2 * big}) {
    pixel_cases.push_back(render("plane-zoneplate", s, "backward", "jsinc", 2,
                                 {fmt::format("objects.0.texture.size=[{},{}]", s, s)}));
    px.push_back(double(s) * s);
  }
  for (int t : {big / 4, big / 2, big}) {
    texel_cases.push_back(serial(
        render("torus-checker", 256, "forward", "jsinc:radius=2", 2,
               {fmt::format("objects.0.texture.size=[{},{}]", t, t), "render.forward_levels=\"level0\""})));
    tx.push_back(double(t) * t);
  }
  for (const Run& r : median_runs(pixel_cases, "filter", runs, dir, log))
    tb.push_back(seconds(r, "raster") + seconds(r, "output") + seconds(r, "filter") + seconds(r, "shade"));
  for (const Run& r : median_runs(texel_cases, "splat", runs, dir, log))
    tf.push_back(seconds(r, "splat") + seconds(r, "samples"));
  const double e_pixels = exponent(px, tb), e_texels = exponent(tx, tf);
  std::cout << fmt::format(
      "\ntime ~ pixels^{:.2f} (backward jsinc, plane-zoneplate {}..{}^2, texture as large); time ~ "
      "texels^{:.2f} (forward jsinc:radius=2, torus-checker 256^2, textures {}..{}^2 at level 0)\n",
      e_pixels, big / 2, 2 * big, e_texels, big / 4, big);
  out["exponent_pixels"] = e_pixels;
  out["exponent_texels"] = e_texels;

  // 5. Peak memory beyond the texture pyramid, per pixel (less the tool's own baseline: the
  //    libraries, measured on a 16 x 16 render of the same scene with a 16 x 16 texture).
  {
    const Run base = run_splat(
        render("plane-zoneplate", 16, "backward", "jsinc", 2, {"objects.0.texture.size=[16,16]"}), dir, log);
    nlohmann::json mem;
    for (const auto& [mapping, size] :
         {std::pair<std::string, int>{"backward", big}, {"forward", big}, {"forward", 2 * big}}) {
      const Run r = run_splat(render("plane-zoneplate", size, mapping, "jsinc", 2), dir, log);
      const double pyramid =
          1024.0 * 1024 * 16 * 4 / 3;  // the scene's 1024^2 RGBA float texture and its levels
      const double per_pixel = (r.max_rss_kb - base.max_rss_kb) * 1024.0 - pyramid;
      std::cout << fmt::format(
          "peak RSS {} {}^2: {:.0f} MB; beyond the baseline ({:.0f} MB) and the pyramid ({:.0f} MB): "
          "{:.1f} bytes per pixel\n",
          mapping, size, r.max_rss_kb / 1024.0, base.max_rss_kb / 1024.0, pyramid / 1048576,
          per_pixel / (double(size) * size));
      mem[fmt::format("{}_{}", mapping, size)] = {{"peak_rss_bytes", r.max_rss_kb * 1024.0},
                                                  {"bytes_per_pixel", per_pixel / (double(size) * size)}};
    }
    out["memory"] = mem;
  }
  // Surfels per second (docs/points.md), the same splatter, 2 threads, beside the texels' rate
  // of step 1: plane-zoneplate's texels as a cloud (each splat its texel's, the same level of
  // detail's threshold), and the bunny as its cloud of 34,835 surfels. After step 5: the cloud
  // is made in this process, whose peak memory its children would report as theirs.
  {
    size_t surfels = 0;
    const std::string cloud = write_texel_cloud(scenes, dir, surfels);
    const std::vector<std::string> texel_args =
        serial(render("plane-zoneplate", big / 2, "forward", "jsinc:radius=2", 2));
    std::vector<std::string> cloud_args = texel_args;
    cloud_args[2] = cloud;  // after "stages:serial" and "render"
    // The texels again, taking turns with the cloud run by run, the same work: the splats in
    // view and the kernel evaluations of the two.
    const std::vector<Run> both = median_runs({texel_args, cloud_args}, "splat", runs, dir, log);
    auto in_view = [](const Run& r) {
      return r.stats["splats"].get<double>() - r.stats["splats_out_of_view"].get<double>();
    };
    const Run& t = both[0];
    const Run& r = both[1];
    const double rate = in_view(r) / seconds(r, "splat"),
                 with_sampling = in_view(r) / (seconds(r, "splat") + seconds(r, "samples"));
    const double texels = in_view(t) / seconds(t, "splat"),
                 texels_with_sampling = in_view(t) / (seconds(t, "splat") + seconds(t, "samples"));
    std::cout << fmt::format(
        "forward, 2 threads, plane-zoneplate's {:.3g} texels as surfels {}^2, jsinc:radius=2: {:.3g} in view "
        "in {:.3f} s ({:.3g} kernel evaluations, {:.3f}x the texels'): {:.3g} surfels/s, {:.2f}x the texels' "
        "{:.3g}/s; {:.3g}/s with sampling, {:.2f}x the texels' {:.3g}/s\n",
        static_cast<double>(surfels), big / 2, in_view(r), seconds(r, "splat"),
        r.stats["kernel_evaluations"].get<double>(),
        r.stats["kernel_evaluations"].get<double>() / t.stats["kernel_evaluations"].get<double>(), rate,
        rate / texels, texels, with_sampling, with_sampling / texels_with_sampling, texels_with_sampling);
    out["forward_texel_cloud_surfels_per_second"] = rate;
    out["forward_texel_cloud_over_texels"] = rate / texels;
    out["forward_texel_cloud_over_texels_with_sampling"] = with_sampling / texels_with_sampling;
  }
  {
    const Run r =
        median_run(render("bunny-points", big, "forward", "jsinc:radius=2", 2), "splat", runs, dir, log);
    const double splats = r.stats["splats"].get<double>();
    const double rate = splats / seconds(r, "splat");
    const double evaluations = r.stats["kernel_evaluations"].get<double>() / seconds(r, "splat");
    // A surfel of the bunny spans many more pixels than a minified texel: the kernel's
    // evaluations per second compare the two paths' work.
    std::cout << fmt::format(
        "forward, 2 threads, bunny-points {}^2, jsinc:radius=2: {:.3g} surfels in {:.3f} s: {:.3g} "
        "surfels/s, {:.3g} kernel evaluations/s ({:.2f}x the texels')\n",
        big, splats, seconds(r, "splat"), rate, evaluations,
        evaluations / out["forward_splat_evaluations_per_second"].get<double>());
    out["forward_surfels_per_second"] = rate;
    out["forward_surfel_evaluations_per_second"] = evaluations;
  }

  // Gaussian splat scenes (docs/gaussians.md): the flat-Gaussian bunny, 2 threads, every filter:
  // Gaussians and megapixels a second of the whole render, Gaussians a second prepared (read,
  // projected, sorted), Gaussian-pixel pairs a second composited, and the pair loop's bare bound
  // (the affine compositor's tile loop alone: bare_pair_rate).
  // And with --capture, a capture's table at 1920 x 1080 from its own camera (camera N of its
  // cameras.json, else its framing).
  {
    const double bare = bare_pair_rate(2);
    auto gaussian_table = [&](const std::string& title, double megapixels,
                              const std::function<std::vector<std::string>(const char*)>& args_of) {
      std::cout << fmt::format(
          "\n| gaussians, {}, 2 threads | whole (s) | Gaussians / s | megapixels / s | "
          "prepared / s | projected / s | pairs | pairs / s composited | bare bound / rate |\n"
          "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n",
          title);
      nlohmann::json table = nlohmann::json::object();
      for (const char* filter :
           {"dilate:variance=0.3", "compensated", "mip", "ewa", "analytic", "jacobian", "none"}) {
        const Run r = median_run(args_of(filter), "total", runs, dir, log);
        const double drawn = r.stats["gaussians"]["drawn"].get<double>(), total_seconds = seconds(r, "total");
        const double pairs = r.stats["gaussians"]["pairs"].get<double>();
        const double prepared = drawn / seconds(r, "prepare"), composited = pairs / seconds(r, "composite");
        // The projection and harmonics alone, of every Gaussian read (the rest of the preparation
        // is the file's reading and the sort by depth).
        const double projected = r.stats["gaussians"]["read"].get<double>() / seconds(r, "project");
        std::cout << fmt::format(
            "| `{}` | {:.3f} | {:.3g} | {:.3g} | {:.3g} | {:.3g} | {:.3g} | {:.3g} | {:.2f}x |\n", filter,
            total_seconds, drawn / total_seconds, megapixels / total_seconds, prepared, projected, pairs,
            composited, bare / composited);
        const std::string key = std::string(filter).substr(0, std::string(filter).find(':'));
        table[key] = {{"seconds", total_seconds},
                      {"gaussians_per_second", drawn / total_seconds},
                      {"megapixels_per_second", megapixels / total_seconds},
                      {"prepared_per_second", prepared},
                      {"projected_per_second", projected},
                      {"pairs", pairs},
                      {"pairs_per_second", composited}};
      }
      return table;
    };
    const nlohmann::json table = gaussian_table(
        fmt::format("bunny-gaussians {}^2", big), static_cast<double>(big) * big / 1e6,
        [&](const char* filter) {
          std::vector<std::string> args = render("bunny-gaussians", big, "backward", filter, 2);
          // the Gaussians' own registry
          *std::find(args.begin(), args.end(), "--filter") = "--gaussian-filter";
          return args;
        });
    for (const auto& [key, row] : table.items()) {
      out["gaussians_" + key + "_per_second"] = row["gaussians_per_second"];
      out["gaussians_" + key + "_megapixels_per_second"] = row["megapixels_per_second"];
    }
    out["gaussians"] = table;
    if (!o.capture.empty()) {
      const int w = o.quick ? 480 : 1920, h = o.quick ? 270 : 1080;
      out["capture"] =
          gaussian_table(fmt::format("{} {}x{}, camera {}", o.capture, w, h, o.capture_index),
                         static_cast<double>(w) * h / 1e6, [&](const char* filter) {
                           std::vector<std::string> args = {"render",
                                                            o.capture,
                                                            "-o",
                                                            dir + "/out.png",
                                                            "--gaussian-filter",
                                                            filter,
                                                            "--threads",
                                                            "2",
                                                            "--set",
                                                            fmt::format("camera.width={}", w),
                                                            "--set",
                                                            fmt::format("camera.height={}", h)};
                           if (o.capture_index > 0)
                             args.insert(args.end(), {"--camera-index", std::to_string(o.capture_index)});
                           return args;
                         });
    }
    std::cout << fmt::format("bare pair loop: {:.3g} pairs / s on 2 threads\n", bare);
    out["gaussians_bare_pairs_per_second"] = bare;
  }

  // 6. What takes renders in this process, last: its own peak memory is inherited by the children
  //    it starts, whose rusage would report it. The ground plane's two images against each other
  //    inside (the renders of step 3 made once more, untimed).
  {
    std::vector<std::string> sets = {fmt::format("camera.width={}", big),
                                     fmt::format("camera.height={}", big)};
    if (o.quick) sets.push_back("objects.0.texture.size=[1024,1024]");
    const Scene ground = load_scene(scenes + "/ground-horizon.json", sets);
    SceneRenderOptions ro;
    ro.quiet = true;
    ro.threads = 2;
    const InteriorAgreement a = interior_agreement(render_scene(ground, Mapping::forward, ro),
                                                   render_scene(ground, Mapping::backward, ro));
    std::cout << fmt::format("ground-horizon {}^2, inside ({} px): forward vs backward {:.2f} dB\n", big,
                             a.pixels, a.psnr);
    out["ground"]["interior_psnr"] = a.psnr;
  }
  // Backward lookups per second per thread.
  out["backward_lookups"] = bench_lookups(scenes, big, o.quick ? 1 : 2 * runs + 1);

  out["cores"] = std::thread::hardware_concurrency();
  if (!o.json.empty())
    write_file_atomic(o.json, out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  return 0;
}

}  // namespace

std::function<int()> add_bench_render(CLI::App* bench) {
  auto o = std::make_shared<BenchRenderOptions>();
  CLI::App* sub = bench->add_subcommand(
      "render", "renderer goals: lookups/s vs OIIO, splats/s, forward vs backward, scaling, growth, memory");
  sub->add_option("--dir", o->dir, "folder for outputs, stats and the log");
  sub->add_option("--runs", o->runs, "runs of each case (median reported)")->check(CLI::Range(1, 50));
  sub->add_option("--json", o->json, "also write the results to this JSON file");
  sub->add_flag("--quick", o->quick, "one run per case at a quarter of the sizes (a smoke test)");
  sub->add_option("--baseline", o->baseline,
                  "another build's splat: the splatter's cases run by both, taking turns (before and after)")
      ->check(CLI::ExistingFile);
  sub->add_option(
         "--capture", o->capture,
         "a Gaussian capture (3DGS or compressed PLY, .splat, or a scene): every filter at 1920 x 1080 "
         "from its camera (camera 0 of a cameras.json beside it, else its framing)")
      ->check(CLI::ExistingFile);
  sub->add_option("--capture-index", o->capture_index, "the capture's camera N of its cameras.json")
      ->check(CLI::Range(0, 1048576));
  return [o, sub] { return sub->parsed() ? run_bench_render(*o) : -1; };
}

}  // namespace splat
