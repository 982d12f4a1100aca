/// `splat study boundary|kernels|sweep|figure2`: the studies (study.hpp), each writing its
/// images, CSV, plots and a summary (Markdown and JSON) into one folder.

#include <iostream>
#include <sstream>

#include "core/base/error.hpp"
#include "splat/app/commands.hpp"
#include "splat/reference/reference.hpp"
#include "splat/studies/study.hpp"

namespace splat {

namespace {

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string s; std::getline(ss, s, ';');)
    if (!s.empty()) out.push_back(s);
  return out;
}

std::pair<int, int> parse_shard(const std::string& text) {
  int i = 0, n = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &i, &slash, &n, &extra) != 3 || slash != '/' || n < 1 || i < 0 ||
      i >= n)
    usage_error("--shard", "'{}' is not i/n with 0 <= i < n", text);
  return {i, n};
}

void add_common(CLI::App* sub, StudyOptions& o, std::string& out, std::string& pixel) {
  sub->add_option("-o,--output", out, "output folder")->required();
  sub->add_option("--set", o.sets, "PATH=VALUE: override one scene value");
  sub->add_option("--spp", o.spp, "reference: N x N samples per pixel")->check(CLI::Range(1, 64));
  sub->add_option("--pixel", pixel, "reference pixel filter: gaussian (sigma 1/2 px), lanczos3, box");
  sub->add_option("--band", o.band, "boundary band width d in pixels")->check(CLI::Range(0.0, 1e6));
  sub->add_option("--threads", o.threads, "threads (0: all cores)")->check(CLI::Range(0, 1024));
  sub->add_flag("--quiet", o.quiet, "no progress line, no summary on stdout");
}

// The options every scene study shares, from the parsed command line.
template <class T>
void take_common(const StudyOptions& from, const std::string& pixel, const std::string& out, T& to) {
  to.out_dir = out;
  to.sets = from.sets;
  to.spp = from.spp;
  to.pixel = parse_pixel_filter(pixel, "--pixel");
  to.band = from.band;
  to.threads = from.threads;
  to.quiet = from.quiet;
}

}  // namespace

Command add_study_command(CLI::App& app) {
  CLI::App* study =
      app.add_subcommand("study", "studies: boundary, kernels, sweep, figure2, zoom (see each --help)");
  study->require_subcommand(1);

  struct All {
    StudyOptions boundary;
    std::string boundary_scene, boundary_out, boundary_shard = "0/1";
    KernelStudyOptions kernels;
    std::string kernels_out, kernels_filters;
    bool kernels_no_forward = false;
    SweepOptions sweep;
    StudyOptions sweep_common;
    std::string sweep_out, sweep_scenes, sweep_filters, sweep_mappings = "backward;forward",
                                                        sweep_shard = "0/1";
    Figure2Options figure2;
    StudyOptions figure2_common;
    std::string figure2_out;
    ZoomStudyOptions zoom;
    std::string zoom_scene, zoom_out, zoom_filters, zoom_scales, zoom_shard = "0/1";
    std::string pixel[3] = {"gaussian", "gaussian", "gaussian"};
  };
  auto a = std::make_shared<All>();

  CLI::App* b =
      study->add_subcommand("boundary", "where forward mapping's error lives: interior vs boundary band");
  b->add_option("scene", a->boundary_scene, "scene file")->required();
  b->add_option("--filter", a->boundary.filter, "splattable filter SPEC (default: the scene's)");
  b->add_option("--shard", a->boundary_shard,
                "i/n: render every n-th of the reference and the variants into DIR/parts (a cluster's jobs)");
  b->add_flag("--merge", a->boundary.merge,
              "score the shards' parts: the files one shard writes, byte for byte");
  add_common(b, a->boundary, a->boundary_out, a->pixel[0]);

  CLI::App* k =
      study->add_subcommand("kernels", "the paper's Fig. 1, frequency responses, the grating table");
  k->add_option("-o,--output", a->kernels_out, "output folder")->required();
  k->add_option("--filters", a->kernels_filters, "SPECs separated by ';' (default: every registry entry)");
  k->add_flag("--backward-only", a->kernels_no_forward,
              "do not also measure the splattable kernels splatted");
  k->add_option("--threads", a->kernels.threads, "threads (0: all cores)")->check(CLI::Range(0, 1024));

  CLI::App* s = study->add_subcommand("sweep", "scenes x filters x mappings scored against the reference");
  s->add_option("--scenes", a->sweep_scenes, "scene files separated by ';'")->required();
  s->add_option("--filters", a->sweep_filters, "filter SPECs separated by ';'")->required();
  s->add_option("--mappings", a->sweep_mappings, "backward;forward (forward only for splattable filters)");
  s->add_option("--shard", a->sweep_shard,
                "i/n: run every n-th cell starting at i (Slurm arrays, GNU parallel)");
  s->add_flag("--merge", a->sweep.merge, "gather the shards' rows into sweep.csv, sweep.md and montage.png");
  add_common(s, a->sweep_common, a->sweep_out, a->pixel[1]);

  CLI::App* f =
      study->add_subcommand("figure2", "the paper's Fig. 2: trilinear, EWA and jsinc, both mappings");
  f->add_option("--scene", a->figure2.scene, "scene file (default: scenes/bunny-text.json)");
  add_common(f, a->figure2_common, a->figure2_out, a->pixel[2]);

  CLI::App* z = study->add_subcommand(
      "zoom", "a Gaussian scene's screen-space filters by scale, against its reference");
  z->add_option("scene", a->zoom_scene, "scene file of Gaussian objects")->required();
  z->add_option("-o,--output", a->zoom_out, "output folder")->required();
  z->add_option("--filters", a->zoom_filters,
                "Gaussian filter SPECs separated by ';' (default: all but none)");
  z->add_option("--scales", a->zoom_scales,
                "scales separated by ';' (default: 1/8;1/4;1/2;1;2;4 as decimals)");
  z->add_option("--set", a->zoom.sets, "PATH=VALUE: override one scene value");
  z->add_option("--spp", a->zoom.spp, "reference: N x N samples per pixel")->check(CLI::Range(1, 64));
  z->add_option("--threads", a->zoom.threads, "threads (0: all cores)")->check(CLI::Range(0, 1024));
  z->add_flag("--quiet", a->zoom.quiet, "no summary on stdout");
  z->add_option("--shard", a->zoom_shard, "i/n: render every n-th scale into DIR/parts (a cluster's jobs)");
  z->add_flag("--merge", a->zoom.merge, "score the shards' parts: the files one shard writes, byte for byte");

  return [a, b, k, s, f, z] {
    if (z->parsed()) {
      a->zoom.out_dir = a->zoom_out;
      a->zoom.filters = split_list(a->zoom_filters);
      if (!a->zoom_scales.empty()) {
        a->zoom.scales.clear();
        for (const std::string& t : split_list(a->zoom_scales)) {
          char* end = nullptr;
          const double v = std::strtod(t.c_str(), &end);
          if (*end != '\0' || !(v > 0 && v <= 8)) usage_error("--scales", "'{}' is not a scale in (0, 8]", t);
          a->zoom.scales.push_back(v);
        }
      }
      std::tie(a->zoom.shard, a->zoom.shards) = parse_shard(a->zoom_shard);
      study_zoom(a->zoom_scene, a->zoom);
      return 0;
    }
    if (b->parsed()) {
      take_common(a->boundary, a->pixel[0], a->boundary_out, a->boundary);
      std::tie(a->boundary.shard, a->boundary.shards) = parse_shard(a->boundary_shard);
      study_boundary(a->boundary_scene, a->boundary);
    } else if (k->parsed()) {
      a->kernels.out_dir = a->kernels_out;
      a->kernels.filters = split_list(a->kernels_filters);
      a->kernels.forward = !a->kernels_no_forward;
      study_kernels(a->kernels);
    } else if (s->parsed()) {
      SweepOptions& o = a->sweep;
      take_common(a->sweep_common, a->pixel[1], a->sweep_out, o);
      o.scenes = split_list(a->sweep_scenes);
      o.filters = split_list(a->sweep_filters);
      for (const std::string& m : split_list(a->sweep_mappings))
        o.mappings.push_back(parse_mapping(m, "--mappings"));
      std::tie(o.shard, o.shards) = parse_shard(a->sweep_shard);
      study_sweep(o);
    } else if (f->parsed()) {
      take_common(a->figure2_common, a->pixel[2], a->figure2_out, a->figure2);
      study_figure2(a->figure2);
    }
    return 0;
  };
}

const CommandRegistration registered_study{60, add_study_command};

}  // namespace splat
