/// `splat reference SCENE.json --spp N -o REF.exr`: the reference job (splat/jobs/reference_job.hpp)
/// from the command line; or, of an image (`splat reference IN.png --homography ...`), the warp
/// job with the supersample filter.

#include <iostream>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "core/image/image_io.hpp"
#include "splat/app/commands.hpp"
#include "splat/app/warp_command.hpp"
#include "splat/jobs/reference_job.hpp"

namespace splat {

namespace {

struct ReferenceCliOptions {
  ReferenceRequest request;
  std::string input, output = "reference.exr", stats_json;
  WarpCommand warp;
};

int run_reference_command(ReferenceCliOptions o) {
  ReferenceRequest& q = o.request;
  if (!can_write_image(o.output)) usage_error("-o", "no image format for '{}'", o.output);
  // Checked before either job, as a scene's reference checks them.
  const std::string warp_filter = reference_warp_filter(q);
  if (!is_scene_input(o.input)) {
    // A warp: the same job as `splat warp` with the reference as its filter.
    if (!q.scene.sets.empty())
      usage_error("--set", "--set applies to scene files, not to warps of '{}'", o.input);
    if (!q.window.empty())
      usage_error("--window", "--window applies to scene files, not to warps of '{}'", o.input);
    o.warp.input = o.input;
    o.warp.output = o.output;
    o.warp.stats_json = o.stats_json;
    o.warp.request.filter = warp_filter;
    o.warp.request.threads = q.threads;
    return run_warp_command(o.warp);
  }
  if (!o.warp.homography.empty() || !o.warp.corners.empty() || !o.warp.size.empty())
    usage_error("--homography", "--homography, --corners and --size are for warps; '{}' is a scene", o.input);
  q.scene.path = o.input;
  ReferenceJob job = run_reference(q);
  write_reference(job, o.output, o.stats_json);
  if (!q.quiet && job.render.undersampled_pixels > 0)
    std::cerr << fmt::format(
        "splat: reference: {} covered pixels hold more than {} texels per pixel along an axis "
        "(raise --spp to resolve them)\n",
        job.render.undersampled_pixels, q.spp);
  return 0;
}

}  // namespace

Command add_reference_command(CLI::App& app) {
  auto o = std::make_shared<ReferenceCliOptions>();
  ReferenceRequest& q = o->request;
  WarpCommand& w = o->warp;
  CLI::App* sub = app.add_subcommand(
      "reference", "supersampled reference of a scene, or of a warp of an image (--homography/--corners)");
  sub->add_option("input", o->input, "scene file (.json), or an image to warp")->required();
  sub->add_option("-o,--output", o->output, "output image; EXR holds R, G, B, A (coverage), Z, undersampled");
  sub->add_option("--spp", q.spp, "N: N x N stratified samples per pixel")->check(CLI::Range(1, 64));
  sub->add_option("--pixel", q.pixel, "pixel filter: gaussian (sigma 1/2 px), lanczos3, box");
  sub->add_option("--recon", q.recon, "texture reconstruction: catmull-rom, lanczos4");
  sub->add_option("--set", q.scene.sets, "PATH=VALUE: override one scene value");
  sub->add_option("--window", q.window, "x0,y0,x1,y1: only pixels [x0, x1) x [y0, y1) of a scene's image");
  sub->add_option("--homography", w.homography, "warp: \"h11 ... h33\", output -> input");
  sub->add_option("--corners", w.corners, "warp: output positions of the input's TL, TR, BR, BL");
  sub->add_option("--size", w.size, "warp: output size WxH (default: the input's)");
  sub->add_option("--address", w.request.address, "warp: outside the input: border, clamp, wrap");
  sub->add_option("--colorspace", w.request.colorspace, "warp: auto, linear, srgb");
  sub->add_flag("--allow-horizon", w.request.allow_horizon,
                "warp: render a map whose horizon crosses the output");
  sub->add_option("--threads", q.threads, "threads (0: all cores)")->check(CLI::Range(0, 1024));
  sub->add_option("--stats-json", o->stats_json, "write timings and counters to this JSON file");
  sub->add_flag("--quiet", q.quiet, "no progress line");
  return [o] { return run_reference_command(*o); };
}

const CommandRegistration registered_reference{40, add_reference_command};

}  // namespace splat
