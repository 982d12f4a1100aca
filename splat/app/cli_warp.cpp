/// `splat warp IN OUT --homography "h11 ... h33"`: a 2D warp by a homography that maps output
/// pixel coordinates to input pixel coordinates (Eq. 1, destination to source; centers at +1/2,
/// y down). `--corners` gives the output positions of the input's four corners instead.

#include <filesystem>
#include <iostream>
#include <sstream>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/base/mapping.hpp"
#include "core/base/parallel.hpp"
#include "core/filters/filter_registry.hpp"
#include "core/filters/homography_map.hpp"
#include "core/image/image_io.hpp"
#include "splat/app/commands.hpp"
#include "splat/app/warp_options.hpp"
#include "splat/backward/backward.hpp"
#include "splat/forward/splatter.hpp"
#include "splat/render/warp.hpp"

namespace splat {

namespace {

std::array<Vec2, 4> parse_corners(const std::string& text) {
  std::string s = text;
  for (char& c : s)
    if (c == ',') c = ' ';
  std::istringstream in(s);
  std::vector<double> v;
  double d;
  while (in >> d) v.push_back(d);
  if (!in.eof() || v.size() != 8)
    usage_error("--corners",
                "expected 4 points 'x,y x,y x,y x,y' (top-left, top-right, bottom-right, bottom-left)");
  return {Vec2(v[0], v[1]), Vec2(v[2], v[3]), Vec2(v[4], v[5]), Vec2(v[6], v[7])};
}

void check_writable_format(const std::string& path, const std::string& where) {
  if (!can_write_image(path)) usage_error(where, "no image format for '{}'", path);
}

}  // namespace

int run_warp(const WarpOptions& o) {
  Stopwatch total;
  const bool forward = parse_mapping(o.mapping, "--mapping") == Mapping::forward;
  const Normalization normalization = parse_policy<Normalization>(o.normalization, "--normalization");
  const SplatSupport support = parse_policy<SplatSupport>(o.splat_support, "--splat-support");
  if (o.homography.empty() == o.corners.empty())
    usage_error("warp", "give exactly one of --homography and --corners");
  const Addressing address = parse_addressing(o.address, "--address");
  const ColorSpace colorspace = parse_colorspace(o.colorspace, "--colorspace");
  std::unique_ptr<Filter> filter = make_filter(o.filter, "--filter");
  if (forward) require_splattable(*filter, o.filter, "--filter");
  check_writable_format(o.output, o.output);
  if (!o.stats_json.empty() && std::filesystem::path(o.stats_json).extension() != ".json")
    usage_error("--stats-json", "'{}' should end in .json", o.stats_json);

  Stopwatch load;
  LoadedImage in = read_image(o.input, colorspace);
  const int in_w = in.image.width(), in_h = in.image.height();
  auto [out_w, out_h] = o.size.empty() ? std::pair<int, int>{in_w, in_h} : parse_size(o.size, "--size");
  Homography h =
      o.homography.empty()
          ? Homography::fit(parse_corners(o.corners),
                            {Vec2(0, 0), Vec2(in_w, 0), Vec2(in_w, in_h), Vec2(0, in_h)}, "--corners")
          : Homography::parse(o.homography, "--homography");
  if (!o.allow_horizon) check_horizon(h, out_w, out_h, o.homography.empty() ? "--corners" : "--homography");
  Texture texture(std::move(in.image), address);
  filter->prepare(texture);
  const double load_seconds = load.seconds();

  WriteOptions wo;
  wo.channels = stored_channels(o.output, in.channels);
  // auto: the output is encoded the way the input was decoded (docs/design.md section 9), so an input
  // that declares itself linear stays linear; float formats (EXR) are linear in any case.
  wo.colorspace = colorspace == ColorSpace::automatic && !in.decoded_srgb ? ColorSpace::linear : colorspace;
  wo.metadata = {{"splat:filter", filter->to_string()}, {"splat:homography", h.to_string()}};

  Stopwatch filtering;
  const int threads = resolve_threads(o.threads);
  WarpOutput result;
  // A backward warp to an 8-bit format encodes each tile as it is filtered (the filter time
  // includes that): the float image of the output, 16 bytes a pixel, is never made, nor its
  // pages faulted in (a tenth of a 2048^2 warp's time on this project's machine).
  const bool streamed = !forward && !is_float_format(o.output);
  Image8 codes;
  if (streamed) {
    codes = make_image8(out_w, out_h, wo);
    result.stats = render_backward_tiles(
        texture, HomographyMap(h), *filter, out_w, out_h, threads,
        [&](const Tile& t, const Image& pixels) { encode8(pixels, t.x0, t.y0, codes, wo); });
  } else {
    WarpSettings ws;
    ws.forward = forward, ws.normalization = normalization, ws.splat_support = support;
    ws.threads = threads;
    result = warp_image(texture, h, *filter, out_w, out_h, ws);
  }
  const double filter_seconds = filtering.seconds();

  Stopwatch writing;
  if (streamed)
    write_image8(o.output, codes, wo);
  else
    write_image(o.output, result.image, wo);
  const double write_seconds = writing.seconds();

  if (!o.stats_json.empty()) {
    nlohmann::json stats = {{"command", "warp"},
                            {"input", o.input},
                            {"output", o.output},
                            {"filter", filter->to_string()},
                            {"homography", h.to_string()},
                            {"size", {out_w, out_h}},
                            {"texture", texture.to_string()},
                            {"threads", threads},
                            {"pixels", static_cast<uint64_t>(out_w) * out_h},
                            {"beyond_horizon", result.stats.invalid},
                            {"mapping", o.mapping},
                            {"filter_stats", result.stats.to_json()},
                            {"forward", result.forward_stats},
                            {"seconds",
                             {{"load", load_seconds},
                              {"filter", filter_seconds},
                              {"write", write_seconds},
                              {"total", total.seconds()}}}};
    write_file_atomic(o.stats_json,
                      stats.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  }
  return 0;
}

std::pair<int, int> parse_size(const std::string& text, const std::string& where) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X'))
    usage_error(where, "size '{}' is not WxH", text);
  if (w < 1 || h < 1 || w > 16384 || h > 16384)
    usage_error(where, "size {}x{} is outside 1x1 .. 16384x16384", w, h);
  return {w, h};
}

Command add_warp_command(CLI::App& app) {
  auto o = std::make_shared<WarpOptions>();
  CLI::App* sub = app.add_subcommand("warp", "warp an image by a homography (output pixel -> input pixel)");
  sub->add_option("input", o->input, "input image")->required();
  sub->add_option("output", o->output, "output image (PNG, EXR, TIFF, JPEG)")->required();
  sub->add_option("--homography", o->homography, "\"h11 h12 h13 h21 h22 h23 h31 h32 h33\": output -> input");
  sub->add_option("--corners", o->corners,
                  "\"x,y x,y x,y x,y\": output positions of the input's TL, TR, BR, BL corners");
  sub->add_option("--size", o->size, "output size WxH (default: the input's)");
  sub->add_option("--mapping", o->mapping, "backward (per-pixel resampling) or forward (splatting)");
  sub->add_option("--normalization", o->normalization, "forward: normalize (sum w c / sum w), none, alpha");
  sub->add_option(
         "--splat-support", o->splat_support,
         "forward jsinc: footprint (support cut across anisotropic footprints) or kernel (the whole box)")
      ->check(CLI::IsMember({"footprint", "kernel"}));
  sub->add_option("--filter", o->filter, "filter SPEC, e.g. jsinc:radius=3 (see --list-filters)");
  sub->add_option(
      "--address", o->address,
      "outside the input: border (black), clamp, wrap, mirror; or one for s, one for t: mirror,clamp");
  sub->add_option("--colorspace", o->colorspace,
                  "auto (decode 8-bit sRGB, encode output alike), linear, srgb");
  sub->add_option("--threads", o->threads, "threads (0: all cores)")->check(CLI::Range(0, 1024));
  sub->add_option("--stats-json", o->stats_json, "write timings and counters to this JSON file");
  sub->add_flag("--allow-horizon", o->allow_horizon,
                "render a homography whose horizon crosses the output (the far side as border, counted)");
  return [o] { return run_warp(*o); };
}

const CommandRegistration registered_warp{20, add_warp_command};

}  // namespace splat
