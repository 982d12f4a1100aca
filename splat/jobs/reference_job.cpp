#include "splat/jobs/reference_job.hpp"

#include <filesystem>

#include <fmt/format.h>

#include "core/geometry/pixel_window.hpp"
#include "core/image/image_io.hpp"
#include "splat/jobs/stats_file.hpp"
#include "splat/scene/model_scene.hpp"

namespace splat {

namespace fs = std::filesystem;

ReferenceJob run_reference(const ReferenceRequest& q) {
  auto name = [&](std::string_view option) { return option_name(q.caller, option); };
  ReferenceOptions ro;
  ro.spp = q.spp;
  ro.pixel = parse_pixel_filter(q.pixel, name("pixel"));
  ro.reconstruction = parse_reconstruction(q.recon, name("recon"));
  ro.threads = q.threads;
  ro.quiet = q.quiet;
  ReferenceJob job;
  job.spp = q.spp;
  job.source = read_scene(q.scene, q.caller);
  if (!q.window.empty()) ro.window = parse_pixel_window(q.window, name("window"));
  job.render = render_reference(job.source.document.scene, ro);
  return job;
}

bool is_scene_input(const std::string& input) {
  return fs::path(input).extension() == ".json" || is_model_file(input);
}

std::string reference_warp_filter(const ReferenceRequest& q) {
  (void)parse_pixel_filter(q.pixel, option_name(q.caller, "pixel"));
  (void)parse_reconstruction(q.recon, option_name(q.caller, "recon"));
  return fmt::format("supersample:n={},pixel={},recon={}", q.spp, q.pixel, q.recon);
}

void write_reference(ReferenceJob& job, const std::string& output, const std::string& stats_json) {
  ReferenceRender& r = job.render;
  if (!output.empty()) {
    WriteOptions wo;
    wo.metadata = {{"splat:scene", job.source.given},
                   {"splat:reference", r.description},
                   {"splat:undersampled_pixels", std::to_string(r.undersampled_pixels)}};
    const bool exr = is_float_format(output);
    wo.channels = exr ? 4 : 3;
    if (job.source.document.scene.has_gaussians()) {
      wo.colorspace = ColorSpace::display;  // display values, stored as they are (render_job.cpp)
      wo.metadata.emplace_back("splat:values", "display (3DGS composites display values; not linear light)");
    }
    if (exr) {
      wo.extra.push_back({"Z", r.depth});
      wo.extra.push_back({"undersampled", r.undersampled});
    }
    write_image(output, r.color, wo);
    if (!exr) {
      Image map(r.color.width(), r.color.height(), Rgba{0, 0, 0, 1});
      for (size_t i = 0; i < map.pixel_count(); ++i)
        if (r.undersampled[i] > 0) map.data()[i] = {1, 0, 1, 1};
      WriteOptions mo;
      mo.channels = 3;
      mo.colorspace = ColorSpace::linear;
      mo.metadata = {{"splat:aov", "undersampled"},
                     {"splat:range",
                      fmt::format("0 1 (magenta: more than {} texels per pixel along an axis)", job.spp)}};
      const fs::path out(output);
      write_image((out.parent_path() / (out.stem().string() + ".undersampled.png")).string(), map, mo);
    }
    r.stats["output"] = output;
  }
  r.stats["scene"] = job.source.given;
  write_stats_file(stats_json, r.stats);
}

}  // namespace splat
