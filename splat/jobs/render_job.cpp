#include "splat/jobs/render_job.hpp"

#include <filesystem>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/geometry/pixel_window.hpp"
#include "core/image/image_io.hpp"
#include "mesh/camera/camera.hpp"
#include "splat/jobs/stats_file.hpp"
#include "splat/render/aov_images.hpp"
#include "splat/render/render_scene.hpp"
#include "splat/version.hpp"

namespace splat {

namespace fs = std::filesystem;

namespace {

// 4x4 as EXR stores it (row vectors: p' = p M), from a matrix for column vectors.
std::array<float, 16> row_vector_layout(const Eigen::Matrix4d& m) {
  std::array<float, 16> a{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a[4 * r + c] = static_cast<float>(m(c, r));
  return a;
}

// Provenance: the tool and version, the scene as rendered (every override, the mapping and the
// filter resolved), the policies, and the camera as OpenEXR's worldToCamera and worldToNDC:
// camera space x right, y up, looking down -z; NDC x, y in [0, 1] over the image (y down) and
// z = 1 / depth.
void add_provenance(const RenderJob& job, WriteOptions& wo) {
  const Scene& scene = job.scene;
  const nlohmann::json& stats = job.render.stats;
  nlohmann::json json = job.source.document.json;
  json["render"]["mapping"] = to_string(scene.render.mapping);
  // The filter that acted: the texture filter, or a Gaussian scene's screen-space filter.
  json["render"][scene.has_gaussians() ? "gaussian_filter" : "filter"] = stats["filter"];
  wo.metadata = {{"Software", fmt::format("splat {}", version())},
                 {"splat:scene", job.source.absolute},
                 {"splat:scene_json", json.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)},
                 {"splat:mapping", to_string(scene.render.mapping)},
                 {"splat:filter", stats["filter"].get<std::string>()},
                 {"splat:normalization", to_string(scene.render.normalization)},
                 {"splat:visibility", to_string(scene.render.visibility)}};
  if (stats.contains("window")) {
    const auto& w = stats["window"];
    wo.metadata.emplace_back("splat:window", fmt::format("{},{},{},{}", w[0].get<int>(), w[1].get<int>(),
                                                         w[2].get<int>(), w[3].get<int>()));
    wo.metadata.emplace_back("splat:image_size",
                             fmt::format("{}x{}", scene.camera.width, scene.camera.height));
  }
  const Camera camera(scene.camera, scene.file + ":/camera");
  Eigen::Matrix4d world_to_camera = Eigen::Matrix4d::Identity();
  for (int c = 0; c < 3; ++c)
    world_to_camera.block<3, 1>(0, c) =
        camera.to_camera(scene.camera.eye + Vec3::Unit(c)) - camera.to_camera(scene.camera.eye);
  world_to_camera.block<3, 1>(0, 3) = camera.to_camera(Vec3::Zero());
  Eigen::Matrix4d to_ndc = Eigen::Matrix4d::Zero();  // camera space to (x d / W, y d / H, 1, d)
  const Mat3 k = camera.k();
  to_ndc.block<1, 3>(0, 0) = k.row(0) / camera.width();
  to_ndc.block<1, 3>(1, 0) = k.row(1) / camera.height();
  to_ndc(2, 3) = 1;
  to_ndc.block<1, 3>(3, 0) = k.row(2);
  wo.matrices = {{"worldToCamera", row_vector_layout(world_to_camera)},
                 {"worldToNDC", row_vector_layout(to_ndc * world_to_camera)}};
}

}  // namespace

void check_render_output(const std::string& output, Caller caller) {
  if (!can_write_image(output))
    usage_error(caller == Caller::command_line ? "-o" : "output", "no image format for '{}'", output);
}

RenderJob start_render(const RenderRequest& q, SceneRenderOptions& ro) {
  RenderJob job;
  job.source = read_scene(q.scene, q.caller);
  job.scene = job.source.document.scene;
  if (!q.mapping.empty())
    job.scene.render.mapping = parse_mapping(q.mapping, option_name(q.caller, "mapping"));
  const bool forward = job.scene.render.mapping == Mapping::forward;
  job.aovs = parse_aovs(q.aovs, forward, q.caller == Caller::command_line ? "--aov" : "aovs");

  // A name means one filter: a Gaussian scene's are its own registry's (`ewa` there is not the
  // texture kernel), so each kind of scene takes its own option and refuses the other's.
  const std::string filter_option = option_name(q.caller, "filter"),
                    gaussian_option = option_name(q.caller, "gaussian-filter");
  if (job.scene.has_gaussians() && !q.filter.empty())
    usage_error(
        filter_option,
        "a Gaussian scene's filter is {} (dilate, compensated, mip, ewa, analytic, jacobian, none); {} "
        "names a texture filter",
        gaussian_option, filter_option);
  if (!job.scene.has_gaussians() && !q.gaussian_filter.empty())
    usage_error(gaussian_option,
                "is for Gaussian splat scenes; this scene's objects are meshes or clouds ({})",
                filter_option);
  ro.filter_spec = q.filter;
  ro.filter_where = filter_option;
  ro.gaussian_filter_spec = q.gaussian_filter;
  ro.gaussian_filter_where = gaussian_option;
  ro.threads = q.threads;
  ro.quiet = q.quiet;
  ro.planes = planes_for_aovs(job.aovs);
  if (!q.window.empty()) ro.window = parse_pixel_window(q.window, option_name(q.caller, "window"));
  return job;
}

RenderJob run_render(const RenderRequest& q) {
  SceneRenderOptions ro;
  RenderJob job = start_render(q, ro);
  job.render = render_scene(job.scene, ro);
  return job;
}

WriteOptions render_write_options(const RenderJob& job, bool exr) {
  WriteOptions wo;
  add_provenance(job, wo);
  wo.channels = exr ? 4 : 3;
  if (job.scene.has_gaussians()) {
    // 3DGS composites display values, as it trains them: stored as they are and labelled sRGB
    // (no second encoding in a PNG; an EXR holds the same values, not linear light).
    wo.colorspace = ColorSpace::display;
    wo.metadata.emplace_back("splat:values", "display (3DGS composites display values; not linear light)");
  }
  return wo;
}

void write_render(RenderJob& job, const std::string& output, const std::string& stats_json) {
  SceneRender& r = job.render;
  if (!output.empty()) {
    Stopwatch writing;
    const bool exr = is_float_format(output);
    WriteOptions wo = render_write_options(job, exr);
    if (exr) wo.extra = aov_channels(r, job.aovs);
    write_image(output, r.color, wo);
    if (!exr) {
      const fs::path out(output);
      for (const std::string& a : job.aovs)
        write_false_color((out.parent_path() / (out.stem().string() + "." + a + ".png")).string(), r, a);
    }
    r.stats["seconds"]["write"] = writing.seconds();
    r.stats["output"] = output;
  }
  r.stats["scene"] = job.source.absolute;
  write_stats_file(stats_json, r.stats);
}

}  // namespace splat
