/// `splat reference SCENE.json --spp N -o REF.exr` (docs/design.md section 7): the supersampled
/// reference of a scene (reference.hpp), or of a warp (`splat reference IN.png --homography ...`,
/// the warp job with the supersample filter). The reconstruction and pixel filter are stated in
/// the output's metadata ("splat:reference"); pixels where N x N samples are fewer than the texels
/// a pixel covers are a map (EXR channel "undersampled", or OUT.undersampled.png) and a count.

#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/geometry/pixel_window.hpp"
#include "core/image/image_io.hpp"
#include "splat/app/commands.hpp"
#include "splat/app/warp_options.hpp"
#include "splat/reference/reference.hpp"
#include "splat/scene/model_scene.hpp"
#include "splat/scene/scene.hpp"

namespace splat {

namespace fs = std::filesystem;

namespace {

struct ReferenceCliOptions {
  std::string input, output = "reference.exr", pixel = "gaussian", recon = "catmull-rom", stats_json, window;
  std::vector<std::string> sets;
  WarpOptions warp;
  int spp = 16, threads = 0;
  bool quiet = false;
};

int run_reference(ReferenceCliOptions o) {
  if (!can_write_image(o.output)) usage_error("-o", "no image format for '{}'", o.output);
  ReferenceOptions ro;
  ro.spp = o.spp;
  ro.pixel = parse_pixel_filter(o.pixel, "--pixel");
  ro.reconstruction = parse_reconstruction(o.recon, "--recon");
  ro.threads = o.threads;
  ro.quiet = o.quiet;

  if (fs::path(o.input).extension() != ".json" && !is_model_file(o.input)) {
    // A warp: the same job as `splat warp` with the reference as its filter.
    if (!o.sets.empty()) usage_error("--set", "--set applies to scene files, not to warps of '{}'", o.input);
    if (!o.window.empty())
      usage_error("--window", "--window applies to scene files, not to warps of '{}'", o.input);
    o.warp.input = o.input;
    o.warp.output = o.output;
    o.warp.filter = fmt::format("supersample:n={},pixel={},recon={}", o.spp, o.pixel, o.recon);
    o.warp.threads = o.threads;
    o.warp.stats_json = o.stats_json;
    return run_warp(o.warp);
  }
  if (!o.warp.homography.empty() || !o.warp.corners.empty() || !o.warp.size.empty())
    usage_error("--homography", "--homography, --corners and --size are for warps; '{}' is a scene", o.input);

  const Scene scene = load_scene(o.input, o.sets);
  if (!o.window.empty()) ro.window = parse_pixel_window(o.window, "--window");
  ReferenceRender r = render_reference(scene, ro);
  WriteOptions wo;
  wo.metadata = {{"splat:scene", o.input},
                 {"splat:reference", r.description},
                 {"splat:undersampled_pixels", std::to_string(r.undersampled_pixels)}};
  const bool exr = is_float_format(o.output);
  wo.channels = exr ? 4 : 3;
  if (exr) {
    wo.extra.push_back({"Z", r.depth});
    wo.extra.push_back({"undersampled", r.undersampled});
  }
  write_image(o.output, r.color, wo);
  if (!exr) {
    Image map(r.color.width(), r.color.height(), Rgba{0, 0, 0, 1});
    for (size_t i = 0; i < map.pixel_count(); ++i)
      if (r.undersampled[i] > 0) map.data()[i] = {1, 0, 1, 1};
    WriteOptions mo;
    mo.channels = 3;
    mo.colorspace = ColorSpace::linear;
    mo.metadata = {
        {"splat:aov", "undersampled"},
        {"splat:range", fmt::format("0 1 (magenta: more than {} texels per pixel along an axis)", o.spp)}};
    const fs::path out(o.output);
    write_image((out.parent_path() / (out.stem().string() + ".undersampled.png")).string(), map, mo);
  }
  r.stats["scene"] = o.input;
  r.stats["output"] = o.output;
  if (!o.stats_json.empty())
    write_file_atomic(o.stats_json,
                      r.stats.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  if (!o.quiet && r.undersampled_pixels > 0)
    std::cerr << fmt::format(
        "splat: reference: {} covered pixels hold more than {} texels per pixel along an axis "
        "(raise --spp to resolve them)\n",
        r.undersampled_pixels, o.spp);
  return 0;
}

}  // namespace

Command add_reference_command(CLI::App& app) {
  auto o = std::make_shared<ReferenceCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "reference", "supersampled reference of a scene, or of a warp of an image (--homography/--corners)");
  sub->add_option("input", o->input, "scene file (.json), or an image to warp")->required();
  sub->add_option("-o,--output", o->output, "output image; EXR holds R, G, B, A (coverage), Z, undersampled");
  sub->add_option("--spp", o->spp, "N: N x N stratified samples per pixel")->check(CLI::Range(1, 64));
  sub->add_option("--pixel", o->pixel, "pixel filter: gaussian (sigma 1/2 px), lanczos3, box");
  sub->add_option("--recon", o->recon, "texture reconstruction: catmull-rom, lanczos4");
  sub->add_option("--set", o->sets, "PATH=VALUE: override one scene value");
  sub->add_option("--window", o->window, "x0,y0,x1,y1: only pixels [x0, x1) x [y0, y1) of a scene's image");
  sub->add_option("--homography", o->warp.homography, "warp: \"h11 ... h33\", output -> input");
  sub->add_option("--corners", o->warp.corners, "warp: output positions of the input's TL, TR, BR, BL");
  sub->add_option("--size", o->warp.size, "warp: output size WxH (default: the input's)");
  sub->add_option("--address", o->warp.address, "warp: outside the input: border, clamp, wrap");
  sub->add_option("--colorspace", o->warp.colorspace, "warp: auto, linear, srgb");
  sub->add_flag("--allow-horizon", o->warp.allow_horizon,
                "warp: render a map whose horizon crosses the output");
  sub->add_option("--threads", o->threads, "threads (0: all cores)")->check(CLI::Range(0, 1024));
  sub->add_option("--stats-json", o->stats_json, "write timings and counters to this JSON file");
  sub->add_flag("--quiet", o->quiet, "no progress line");
  return [o] { return run_reference(*o); };
}

const CommandRegistration registered_reference{40, add_reference_command};

}  // namespace splat
