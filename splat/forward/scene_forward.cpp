/// Forward mapping of a scene (docs/design.md section 5). Each triangle is rasterized in texture space at
/// texel resolution with the top-left rule (so a chart's shared edges give each texel once);
/// every covered texel center becomes a surface sample: position and normal by barycentric
/// interpolation, the texel's color, the face's tangent frame T = dp/du. It is projected,
/// x_k = pi(p_k), with A_k = D pi(p_k) T and J_k = A_k^-1, and splatted; samples behind the near
/// plane, back-facing, with a degenerate A_k or out of view are culled and counted by cause.

#include <limits>

#include <tbb/parallel_for.h>

#include "core/files.hpp"
#include "core/filter_registry.hpp"
#include "core/footprint.hpp"
#include "core/parallel.hpp"
#include "mesh/raster.hpp"
#include "splat/forward/scene_forward.hpp"
#include "splat/forward/splatter.hpp"
#include "splat/forward/surface_samples.hpp"
#include "splat/scene/scene_objects.hpp"
#include "splat/scene/shading.hpp"

namespace splat {

SceneRender render_scene_forward(const Scene& scene, const SceneRenderOptions& options) {
  Stopwatch total;
  PreparedScene prepared(scene, options.filter_spec, options.filter_where, options.threads);
  const Camera& camera = prepared.camera;
  const Filter& filter = *prepared.filter;
  require_splattable(filter, prepared.filter_spec, prepared.filter_where);
  const std::vector<SceneObject>& objects = prepared.objects;
  GBuffer& g = prepared.gbuffer;  // the depth pass: mesh-depth visibility, and coverage
  // Splatting needs only the visible depth: the faces seen go now, not after the render.
  std::vector<int32_t>().swap(g.face);
  std::vector<ScreenFace>().swap(g.faces);

  const int w = camera.width(), h = camera.height();
  SplatOptions so;
  so.visibility = scene.render.visibility == "fuzzy"      ? Visibility::fuzzy
                  : scene.render.visibility == "none"     ? Visibility::none
                  : scene.render.visibility == "coverage" ? Visibility::coverage
                                                          : Visibility::mesh_depth;
  so.normalization = scene.render.normalization == "none"    ? Normalization::none
                     : scene.render.normalization == "alpha" ? Normalization::alpha
                                                             : Normalization::normalize;
  so.depth_tolerance = scene.render.depth_tolerance;
  so.min_weight = static_cast<float>(scene.render.min_weight);
  so.support = scene.render.splat_support == "kernel" ? SplatSupport::kernel : SplatSupport::footprint;
  so.threads = resolve_threads(options.threads);
  const Rgba background{static_cast<float>(scene.background.x()), static_cast<float>(scene.background.y()),
                        static_cast<float>(scene.background.z()), 0.0f};

  // Samples stream through the splatter wave by wave (docs/design.md section 5, steps 1-5), so they are
  // never all held: the render keeps one set of per-pixel sums and one wave of samples.
  Stopwatch sample_clock;
  SampleOptions sample_options;
  sample_options.max_footprint = splat_max_footprint(filter);
  sample_options.pyramid = scene.render.forward_levels == "pyramid" ||
                           (scene.render.forward_levels == "auto" &&
                            level0_sample_count(objects) > static_cast<double>(sample_options.budget));
  sample_options.where = scene.file;
  SurfaceSamples samples;  // its maps are filled before each wave is splatted
  Stopwatch sums_clock;    // the splatter's per-pixel sums are the splat stage's
  Splatter splatter(filter, samples.maps, g.depth, w, h, so);
  double splat_seconds = sums_clock.seconds();
  uint64_t splat_count = 0;
  stream_surface_samples(objects, camera, sample_options, options.threads, samples,
                         [&](std::span<const std::span<const Splat>> parts) {
                           Stopwatch clock;
                           for (const auto& part : parts) splat_count += part.size();
                           splatter.add(parts);
                           splat_seconds += clock.seconds();
                         });
  const std::vector<SampleCounts>& counts = samples.counts;
  const Mat3 k = camera.k();
  Stopwatch finish_clock;
  SplatResult sr = splatter.finish(background);
  splat_seconds += finish_clock.seconds();
  const double sample_seconds = sample_clock.seconds() - splat_seconds;

  // Deferred shading with the splatted normals, identical to the backward renderer's.
  Stopwatch shade_clock;
  SceneRender out;
  out.color = std::move(sr.color);
  out.depth = std::move(sr.depth);  // sum w d / sum w: where the splats put the surface
  out.normal = std::move(sr.normal);
  out.weight = std::move(sr.weight);
  out.count = std::move(sr.count);
  out.guarded = std::move(sr.guarded_mask);
  const Mat3 k_inv = k.inverse();
  Mat3 to_world;  // camera -> world rotation, from the camera's own map
  for (int c = 0; c < 3; ++c) to_world.col(c) = camera.to_camera(scene.camera.eye + Vec3::Unit(c));
  to_world.transposeInPlace();
  in_arena(so.threads, [&] {
    tbb::parallel_for(0, h, [&](int y) {
      for (int x = 0; x < w; ++x) {
        const size_t i = static_cast<size_t>(y) * w + x;
        if (out.count[i] == 0 || out.normal[i].squaredNorm() == 0) continue;
        // The ray through the pixel center: to_viewer = -direction (exactly (eye - p) / |eye - p|).
        const Vec3 ray = to_world * (k_inv * Vec3(x + 0.5, y + 0.5, 1));  // from the eye into the scene
        const Vec3 to_viewer = -ray.normalized();
        Rgba c = out.color.at(x, y);
        const float alpha = c.a;
        if (scene.render.normalization == "alpha") {
          // shade the surface color, then composite again over the background
          const Rgba surface{(c.r - (1 - alpha) * background.r) / std::max(alpha, 1e-6f),
                             (c.g - (1 - alpha) * background.g) / std::max(alpha, 1e-6f),
                             (c.b - (1 - alpha) * background.b) / std::max(alpha, 1e-6f), 1};
          const Rgba s = shade(surface, out.normal[i].cast<double>(), to_viewer, scene.shading);
          c = {alpha * s.r + (1 - alpha) * background.r, alpha * s.g + (1 - alpha) * background.g,
               alpha * s.b + (1 - alpha) * background.b, alpha};
        } else {
          c = shade(c, out.normal[i].cast<double>(), to_viewer, scene.shading);
          c.a = alpha;
        }
        out.color.at(x, y) = c;
      }
    });
  });
  const double shade_seconds = shade_clock.seconds();

  nlohmann::json per_object = nlohmann::json::array();
  uint64_t made = 0;
  for (size_t o = 0; o < objects.size(); ++o) {
    const SampleCounts& c = counts[o];
    made += c.made;
    nlohmann::json stats = object_stats(objects[o]);
    stats["samples"] = c.made;
    stats["culled"] = {{"outside_texture", c.outside_texture},
                       {"behind_near_plane", c.behind},
                       {"back_facing", c.back_facing},
                       {"degenerate_jacobian", c.degenerate}};
    stats["footprint_caps"] = c.footprint_caps;
    stats["pyramid_skipped"] = {{"behind_near_plane", c.skipped_behind},
                                {"off_screen", c.skipped_off_screen},
                                {"back_facing_faces", c.skipped_back_facing}};
    stats["samples_by_level"] = c.by_level;
    per_object.push_back(std::move(stats));
  }
  double weight_sum = 0;
  uint64_t weighted = 0;
  for (size_t i = 0; i < out.weight.size(); ++i)
    if (out.count[i] > 0) weight_sum += out.weight[i], ++weighted;
  out.stats = {{"mapping", "forward"},
               {"filter", filter.to_string()},
               {"visibility", scene.render.visibility},
               {"normalization", scene.render.normalization},
               {"depth_tolerance", scene.render.depth_tolerance},
               {"min_weight", scene.render.min_weight},
               {"splat_support", scene.render.splat_support},
               {"forward_levels", scene.render.forward_levels},
               {"forward_pyramid_used", sample_options.pyramid},
               {"splats_clipped", sr.clipped},
               {"size", {w, h}},
               {"threads", so.threads},
               {"pixels", static_cast<uint64_t>(w) * h},
               {"pixels_covered", prepared.raster_stats.pixels},
               {"pixels_with_weight", weighted},
               {"mean_weight", weighted ? weight_sum / weighted : 0.0},
               {"samples", made},
               {"splats", splat_count},
               {"splats_out_of_view", sr.out_of_view},
               {"kernel_evaluations", sr.kernel_evaluations},
               {"guarded_pixels", sr.guarded},
               {"objects", per_object},
               {"seconds",
                {{"setup", prepared.setup_seconds},
                 {"raster", prepared.raster_seconds},
                 {"samples", sample_seconds},
                 {"splat", splat_seconds},
                 {"shade", shade_seconds},
                 {"total", total.seconds()}}}};
  return out;
}

}  // namespace splat
