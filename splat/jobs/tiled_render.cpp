#include "splat/jobs/tiled_render.hpp"

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/filters/filter_registry.hpp"
#include "core/image/image_io.hpp"
#include "splat/gaussians/gaussian_filter.hpp"
#include "splat/render/aov_images.hpp"

namespace splat {

std::string acting_filter(const RenderJob& job, const SceneRenderOptions& o) {
  const Scene& s = job.scene;
  if (s.has_gaussians()) {
    const bool given = !o.gaussian_filter_spec.empty();
    return parse_gaussian_filter(given ? o.gaussian_filter_spec : s.render.gaussian_filter,
                                 given ? o.gaussian_filter_where : s.render.gaussian_filter_where)
        .spec;
  }
  const bool given = !o.filter_spec.empty();
  return make_filter(given ? o.filter_spec : s.render.filter, given ? o.filter_where : s.render.filter_where)
      ->to_string();
}

namespace {

// The job as its file's header needs it: the scene read and checked, the filter that will act.
RenderJob header_job(const RenderRequest& q, const std::string& output) {
  if (!q.window.empty()) usage_error("window", "a tiled file holds the whole frame: give no window");
  if (!is_float_format(output) || lower_extension(output) != ".exr")
    usage_error("output", "'{}': a frame rendered by tiles is written as a tiled OpenEXR file (.exr)",
                output);
  SceneRenderOptions ro;
  RenderJob job = start_render(q, ro);
  job.render.stats["filter"] = acting_filter(job, ro);
  return job;
}

// The AOVs' channel names, in aov_channels' order.
std::vector<std::string> aov_names(const std::vector<std::string>& aovs) {
  std::vector<std::string> names;
  for (const std::string& a : aovs)
    for (const std::string& n : aov_channel_names(a)) names.push_back(n);
  return names;
}

}  // namespace

TiledRenderFile::TiledRenderFile(const RenderRequest& q, const std::string& output, int tile)
    : TiledRenderFile(header_job(q, output), output, tile) {}

TiledRenderFile::TiledRenderFile(const RenderJob& job, const std::string& output, int tile)
    : m_output(output),
      m_width(job.scene.camera.width),
      m_height(job.scene.camera.height),
      m_writer(output, m_width, m_height, tile, aov_names(job.aovs), render_write_options(job, true)) {}

}  // namespace splat
