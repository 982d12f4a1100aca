/// `splat render SCENE.json`: the render job (splat/jobs/render_job.hpp) from the command line.

#include <sstream>

#include <fmt/format.h>

#include "splat/app/commands.hpp"
#include "splat/jobs/render_job.hpp"

namespace splat {

namespace {

struct RenderCliOptions {
  RenderRequest request;
  std::string output = "render.png", aov, stats_json;
  int camera_index = -1;
};

int run_render_command(RenderCliOptions o) {
  check_render_output(o.output, Caller::command_line);
  if (o.camera_index >= 0) o.request.scene.sets.push_back(fmt::format("camera.index={}", o.camera_index));
  std::stringstream aov_text(o.aov);
  for (std::string a; std::getline(aov_text, a, ',');) o.request.aovs.push_back(a);
  RenderJob job = run_render(o.request);
  write_render(job, o.output, o.stats_json);
  return 0;
}

}  // namespace

Command add_render_command(CLI::App& app) {
  auto o = std::make_shared<RenderCliOptions>();
  RenderRequest& q = o->request;
  CLI::App* sub = app.add_subcommand("render", "render a scene file (backward or forward mapping)");
  sub->add_option("scene", q.scene.path, "scene file (JSON, version 1)");
  sub->add_option("--scene-from", q.scene.from_render,
                  "instead of SCENE: the scene a render's own file (EXR or PNG) says it was made from");
  sub->add_option("-o,--output", o->output,
                  "output image: PNG (color, AOVs beside it) or EXR (all channels)");
  sub->add_option("--mapping", q.mapping, "backward (per-pixel resampling) or forward (splatting)");
  sub->add_option("--filter", q.filter, "filter SPEC, overriding the scene's render.filter");
  sub->add_option("--gaussian-filter", q.gaussian_filter,
                  "a Gaussian scene's filter SPEC (dilate, compensated, mip, ewa, analytic, jacobian, none), "
                  "overriding its render.gaussian_filter");
  sub->add_option("--set", q.scene.sets, "PATH=VALUE: override one scene value, e.g. camera.width=1024");
  sub->add_option("--camera-index", o->camera_index,
                  "render the N-th camera of the scene's camera.from (a capture's cameras.json, a model's "
                  "cameras): the same as --set camera.index=N")
      ->check(CLI::Range(0, 1 << 20));
  sub->add_option("--aov", o->aov,
                  "extra outputs: depth,normal,alpha; forward also weight,leakage,count,guarded");
  sub->add_option("--window", q.window,
                  "x0,y0,x1,y1: render only pixels [x0, x1) x [y0, y1) of the camera's image, the same "
                  "bytes as those pixels of the whole render");
  sub->add_option("--threads", q.threads, "threads (0: all cores)")->check(CLI::Range(0, 1024));
  sub->add_option("--stats-json", o->stats_json, "write timings and counters to this JSON file");
  sub->add_flag("--quiet", q.quiet, "no progress line");
  return [o] { return run_render_command(*o); };
}

const CommandRegistration registered_render{10, add_render_command};

}  // namespace splat
