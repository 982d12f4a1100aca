/// `splat warp IN OUT --homography "h11 ... h33"`: the warp job (splat/jobs/warp_job.hpp) from
/// the command line. The homography maps output pixel coordinates to input pixel coordinates
/// (Eq. 1, destination to source; centers at +1/2, y down); `--corners` gives the output
/// positions of the input's four corners instead.

#include <sstream>
#include <tuple>

#include "core/base/error.hpp"
#include "splat/app/commands.hpp"
#include "splat/app/warp_command.hpp"

namespace splat {

namespace {

std::vector<double> parse_corners(const std::string& text) {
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
  return v;
}

}  // namespace

int run_warp_command(const WarpCommand& o) {
  check_warp_output(o.output, o.stats_json);
  WarpRequest q = o.request;
  q.input = o.input;
  if (!o.homography.empty()) {
    const Mat3 h = Homography::parse(o.homography, "--homography").matrix();
    for (int i = 0; i < 9; ++i) q.homography.push_back(h(i / 3, i % 3));
  }
  if (!o.corners.empty()) q.corners = parse_corners(o.corners);
  if (!o.size.empty()) std::tie(q.width, q.height) = parse_size(o.size, "--size");
  const WarpJob job(std::move(q));
  job.write(o.output, o.stats_json);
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
  auto o = std::make_shared<WarpCommand>();
  WarpRequest& q = o->request;
  CLI::App* sub = app.add_subcommand("warp", "warp an image by a homography (output pixel -> input pixel)");
  sub->add_option("input", o->input, "input image")->required();
  sub->add_option("output", o->output, "output image (PNG, EXR, TIFF, JPEG)")->required();
  sub->add_option("--homography", o->homography, "\"h11 h12 h13 h21 h22 h23 h31 h32 h33\": output -> input");
  sub->add_option("--corners", o->corners,
                  "\"x,y x,y x,y x,y\": output positions of the input's TL, TR, BR, BL corners");
  sub->add_option("--size", o->size, "output size WxH (default: the input's)");
  sub->add_option("--mapping", q.mapping, "backward (per-pixel resampling) or forward (splatting)");
  sub->add_option("--normalization", q.normalization, "forward: normalize (sum w c / sum w), none, alpha");
  sub->add_option(
         "--splat-support", q.splat_support,
         "forward jsinc: footprint (support cut across anisotropic footprints) or kernel (the whole box)")
      ->check(CLI::IsMember({"footprint", "kernel"}));
  sub->add_option("--filter", q.filter, "filter SPEC, e.g. jsinc:radius=3 (see --list-filters)");
  sub->add_option(
      "--address", q.address,
      "outside the input: border (black), clamp, wrap, mirror; or one for s, one for t: mirror,clamp");
  sub->add_option("--colorspace", q.colorspace,
                  "auto (decode 8-bit sRGB, encode output alike), linear, srgb");
  sub->add_option("--threads", q.threads, "threads (0: all cores)")->check(CLI::Range(0, 1024));
  sub->add_option("--stats-json", o->stats_json, "write timings and counters to this JSON file");
  sub->add_flag("--allow-horizon", q.allow_horizon,
                "render a homography whose horizon crosses the output (the far side as border, counted)");
  return [o] { return run_warp_command(*o); };
}

const CommandRegistration registered_warp{20, add_warp_command};

}  // namespace splat
