#include "splat/jobs/warp_job.hpp"

#include <filesystem>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/base/mapping.hpp"
#include "core/base/parallel.hpp"
#include "core/filters/filter_registry.hpp"
#include "core/filters/homography_map.hpp"
#include "splat/backward/backward.hpp"
#include "splat/forward/splatter.hpp"
#include "splat/jobs/stats_file.hpp"

namespace splat {

WarpJob::WarpJob(WarpRequest q) : m_request(std::move(q)) {
  const WarpRequest& r = m_request;
  auto name = [&](std::string_view option) { return option_name(r.caller, option); };
  m_settings.forward = parse_mapping(r.mapping, name("mapping")) == Mapping::forward;
  m_settings.normalization = parse_policy<Normalization>(r.normalization, name("normalization"));
  m_settings.splat_support = parse_policy<SplatSupport>(r.splat_support, name("splat-support"));
  m_settings.threads = resolve_threads(r.threads);
  if (r.homography.empty() == r.corners.empty())
    usage_error(r.caller == Caller::command_line ? "warp" : "homography", "give exactly one of {} and {}",
                name("homography"), name("corners"));
  const Addressing address = parse_addressing(r.address, name("address"));
  m_colorspace = parse_colorspace(r.colorspace, name("colorspace"));
  m_filter = make_filter(r.filter, name("filter"));
  if (m_settings.forward) require_splattable(*m_filter, r.filter, name("filter"));

  Stopwatch load;
  Image input;
  if (!r.input.empty()) {
    LoadedImage in = read_image(r.input, m_colorspace);
    input = std::move(in.image);
    m_channels = in.channels;
    m_decoded_srgb = in.decoded_srgb;
  } else {
    if (r.image.width() < 1 || r.image.height() < 1) usage_error(name("image"), "the image has no pixels");
    input = r.image;
    m_channels = r.channels;
  }
  const int in_w = input.width(), in_h = input.height();
  if (r.width <= 0) m_request.width = in_w;
  if (r.height <= 0) m_request.height = in_h;
  if (!r.corners.empty()) {
    if (r.corners.size() != 8)
      usage_error(name("corners"),
                  "expected 4 (x, y) pairs (top-left, top-right, bottom-right, bottom-left), got {} values",
                  r.corners.size());
    std::array<Vec2, 4> to;
    for (int i = 0; i < 4; ++i) to[i] = Vec2(r.corners[2 * i], r.corners[2 * i + 1]);
    m_h = Homography::fit(to, {Vec2(0, 0), Vec2(in_w, 0), Vec2(in_w, in_h), Vec2(0, in_h)}, name("corners"));
  } else {
    m_h = Homography::of_values(r.homography, name("homography"));
  }
  if (!r.allow_horizon)
    check_horizon(m_h, r.width, r.height, name(r.homography.empty() ? "corners" : "homography"));
  m_texture = Texture(std::move(input), address);
  m_filter->prepare(m_texture);
  m_load_seconds = load.seconds();
}

WarpOutput WarpJob::run() const {
  return warp_image(m_texture, m_h, *m_filter, m_request.width, m_request.height, m_settings);
}

void WarpJob::write(const std::string& output, const std::string& stats_json) const {
  Stopwatch total;
  const WarpRequest& r = m_request;
  const int out_w = r.width, out_h = r.height;
  WriteOptions wo;
  wo.channels = stored_channels(output, m_channels);
  // auto: the output is encoded the way the input was decoded (docs/design.md section 9), so an
  // input that declares itself linear stays linear; float formats (EXR) are linear in any case.
  wo.colorspace =
      m_colorspace == ColorSpace::automatic && !m_decoded_srgb ? ColorSpace::linear : m_colorspace;
  wo.metadata = {{"splat:filter", m_filter->to_string()}, {"splat:homography", m_h.to_string()}};

  Stopwatch filtering;
  WarpOutput result;
  // A backward warp to an 8-bit format encodes each tile as it is filtered (the filter time
  // includes that): the float image of the output, 16 bytes a pixel, is never made, nor its
  // pages faulted in (a tenth of a 2048^2 warp's time on this project's machine).
  const bool streamed = !m_settings.forward && !is_float_format(output);
  Image8 codes;
  if (streamed) {
    codes = make_image8(out_w, out_h, wo);
    result.stats = render_backward_tiles(
        m_texture, HomographyMap(m_h), *m_filter, out_w, out_h, m_settings.threads,
        [&](const Tile& t, const Image& pixels) { encode8(pixels, t.x0, t.y0, codes, wo); });
  } else {
    result = run();
  }
  const double filter_seconds = filtering.seconds();

  Stopwatch writing;
  if (streamed)
    write_image8(output, codes, wo);
  else
    write_image(output, result.image, wo);
  const double write_seconds = writing.seconds();

  if (stats_json.empty()) return;
  write_stats_file(stats_json, {{"command", "warp"},
                                {"input", r.input},
                                {"output", output},
                                {"filter", m_filter->to_string()},
                                {"homography", m_h.to_string()},
                                {"size", {out_w, out_h}},
                                {"texture", m_texture.to_string()},
                                {"threads", m_settings.threads},
                                {"pixels", static_cast<uint64_t>(out_w) * out_h},
                                {"beyond_horizon", result.stats.invalid},
                                {"mapping", r.mapping},
                                {"filter_stats", result.stats.to_json()},
                                {"forward", result.forward_stats},
                                {"seconds",
                                 {{"load", m_load_seconds},
                                  {"filter", filter_seconds},
                                  {"write", write_seconds},
                                  {"total", m_load_seconds + total.seconds()}}}});
}

void check_warp_output(const std::string& output, const std::string& stats_json) {
  if (!can_write_image(output)) usage_error(output, "no image format for '{}'", output);
  if (!stats_json.empty() && std::filesystem::path(stats_json).extension() != ".json")
    usage_error("--stats-json", "'{}' should end in .json", stats_json);
}

}  // namespace splat
