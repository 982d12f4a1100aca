/// Forward mapping of a scene (docs/design.md section 5). Each triangle is rasterized in texture space at
/// texel resolution with the top-left rule (so a chart's shared edges give each texel once);
/// every covered texel center becomes a surface sample: position and normal by barycentric
/// interpolation, the texel's color, the face's tangent frame T = dp/du. It is projected,
/// x_k = pi(p_k), with A_k = D pi(p_k) T and J_k = A_k^-1, and splatted; samples behind the near
/// plane, back-facing, with a degenerate A_k or out of view are culled and counted by cause.

#include <limits>

#include <tbb/parallel_for.h>

#include "core/base/files.hpp"
#include "core/base/parallel.hpp"
#include "core/filters/filter_registry.hpp"
#include "core/filters/kernels.hpp"
#include "core/geometry/footprint.hpp"
#include "mesh/raster/raster.hpp"
#include "splat/forward/face_chart.hpp"
#include "splat/forward/scene_forward.hpp"
#include "splat/forward/splatter.hpp"
#include "splat/forward/surface_samples.hpp"
#include "splat/forward/surfel_samples.hpp"
#include "splat/scene/scene_boundary.hpp"
#include "splat/scene/scene_objects.hpp"
#include "splat/scene/shading.hpp"

namespace splat {

namespace {

// Pixels from a coverage or depth edge that are not yet the interior (as `compare --band`).
constexpr double kInteriorBand = 4;

// The scene's render.* keys as the splatter's options.
SplatOptions splat_options(const Scene& scene, int threads) {
  SplatOptions so;
  so.visibility = scene.render.visibility;
  so.normalization = scene.render.normalization;
  so.depth_tolerance = scene.render.depth_tolerance;
  so.min_weight = static_cast<float>(scene.render.min_weight);
  so.support = scene.render.splat_support;
  so.threads = resolve_threads(threads);
  return so;
}

// Negates the visible depth where the pixel sees the back of its face's sheet (sees_back), as the
// splatter's depth test reads it (SplatAdd): a splat then counts only on its own side of a sheet.
void negate_backs(const Camera& camera, const std::vector<SceneObject>& objects, GBuffer& g, int threads) {
  std::vector<uint8_t> back(g.faces.size());
  in_arena(threads, [&] {
    tbb::parallel_for(size_t{0}, g.faces.size(), [&](size_t i) {
      const ScreenFace& sf = g.faces[i];
      const SceneObject& o = objects[sf.object];
      const Vec3 p[3] = {o.mesh.corner(sf.face, 0), o.mesh.corner(sf.face, 1), o.mesh.corner(sf.face, 2)};
      back[i] = sampling::sees_back(camera, p, o.connectivity.flipped[sf.face] != 0);
    });
    tbb::parallel_for(size_t{0}, g.depth.size(), [&](size_t i) {
      if (g.face[i] >= 0 && back[g.face[i]]) g.depth[i] = -g.depth[i];
    });
  });
}

// Per face of every object, in order: whether the depth pass shows its back at some pixel
// (negate_backs). A face nearly edge-on counts as a front there, so one that a silhouette's
// pixel shows by a tie of depths stays culled: sampled, such faces cost a pixel of bunny-text's
// silhouette its coverage (alpha 1 to 0).
std::vector<uint8_t> backs_seen(const std::vector<SceneObject>& objects, const GBuffer& g) {
  std::vector<size_t> base(objects.size() + 1, 0);
  for (size_t o = 0; o < objects.size(); ++o) base[o + 1] = base[o] + objects[o].mesh.face_count();
  std::vector<uint8_t> shown(g.faces.size(), 0), seen(base.back(), 0);
  for (size_t i = 0; i < g.face.size(); ++i)
    if (g.face[i] >= 0 && g.depth[i] < 0) shown[g.face[i]] = 1;
  for (size_t i = 0; i < g.faces.size(); ++i)
    if (shown[i]) seen[base[g.faces[i].object] + g.faces[i].face] = 1;
  return seen;
}

// The level of detail (the pyramid, blended between levels) unless the scene asks for level 0,
// one sample per texel; `auto` keeps level 0 under the fuzzy z-buffer, which keeps the nearest
// surface at each pixel and clears what lies behind it: two levels' splats of one surface, each
// on its face's plane, differ in depth by more than its tolerance where the surface curves, and
// a coarse splat would clear the finer one's share (holes of no weight).
SampleOptions sample_options(const Scene& scene, const Filter& filter, bool quiet) {
  SampleOptions o;
  o.max_footprint = splat_max_footprint(filter);
  o.pyramid = scene.render.forward_levels == ForwardLevels::pyramid ||
              (scene.render.forward_levels == ForwardLevels::automatic &&
               scene.render.visibility != Visibility::fuzzy);
  o.lod_footprint = scene.render.lod_footprint > 0 ? scene.render.lod_footprint : o.max_footprint / 2;
  o.where = scene.file;
  o.quiet = quiet;
  if (o.pyramid) o.reconstruction = make_reconstruction(filter);
  visit_kernel_filter(filter, [&](const auto& kf) {
    using K = std::decay_t<decltype(kf.kernel())>;
    o.surfel_spacing = !std::is_same_v<K, EwaKernel> && !std::is_same_v<K, GaussianKernel>;
    const K& kernel = kf.kernel();
    o.reconstruction_reach = kernel.half_extent(kernel.footprint(Mat2::Identity())).maxCoeff();
  });
  return o;
}

// Deferred shading with the splatted normals (docs/design.md section 6), identical to the
// backward renderer's; under `alpha` the surface color is shaded, then composited again.
void shade_splats(const Scene& scene, const Camera& camera, const PixelWindow& frame, const Rgba& background,
                  int threads, SceneRender& out) {
  const int w = frame.width();
  const Mat3 k_inv = camera.k().inverse();
  Mat3 to_world;  // camera -> world rotation, from the camera's own map
  for (int c = 0; c < 3; ++c) to_world.col(c) = camera.to_camera(scene.camera.eye + Vec3::Unit(c));
  to_world.transposeInPlace();
  in_arena(threads, [&] {
    tbb::parallel_for(0, frame.height(), [&](int y) {
      for (int x = 0; x < w; ++x) {
        const size_t i = static_cast<size_t>(y) * w + x;
        if (!out.landed[i] || out.normal[i].squaredNorm() == 0) continue;
        // The ray through the pixel center: to_viewer = -direction (exactly (eye - p) / |eye - p|).
        const Vec3 ray =
            to_world * (k_inv * Vec3(frame.x0 + x + 0.5, frame.y0 + y + 0.5, 1));  // into the scene
        const Vec3 to_viewer = -ray.normalized();
        Rgba c = out.color.at(x, y);
        const float alpha = c.a;
        if (scene.render.normalization == Normalization::alpha) {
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
}

// Each object's samples, culled by cause, and pyramid skips, for --stats-json.
nlohmann::json object_sample_stats(const std::vector<SceneObject>& objects,
                                   const std::vector<SampleCounts>& counts) {
  nlohmann::json per_object = nlohmann::json::array();
  for (size_t o = 0; o < objects.size(); ++o) {
    const SampleCounts& c = counts[o];
    nlohmann::json stats = object_stats(objects[o]);
    stats["samples"] = c.made;
    stats["culled"] = {{"outside_texture", c.outside_texture},
                       {"behind_near_plane", c.behind},
                       {"back_facing", c.back_facing},
                       {"degenerate_jacobian", c.degenerate}};
    stats["footprint_caps"] = c.footprint_caps;
    stats["pyramid_skipped"] = {{"behind_near_plane", c.skipped_behind},
                                {"off_screen", c.skipped_off_screen},
                                {"back_facing_faces", c.skipped_back_facing},
                                {"level_without_share", c.skipped_no_share}};
    stats["faces_outside_window"] = c.skipped_outside_window;
    // Levels past the pyramid's top (a uniform or wrapped texture's) and magnified levels, as
    // far as any holds a sample.
    auto used = [](std::vector<uint64_t> v) {
      while (v.size() > 1 && v.back() == 0) v.pop_back();
      return v;
    };
    stats["samples_by_level"] = used(c.by_level);
    std::vector<uint64_t> below = used(c.below_level0);
    if (below.size() == 1 && below[0] == 0) below.clear();
    stats["samples_below_level0"] = below;  // levels -1, -2, ...: texels of 2^L, magnified
    per_object.push_back(std::move(stats));
  }
  return per_object;
}

}  // namespace

SceneRender render_scene_forward(const Scene& scene, const SceneRenderOptions& options) {
  Stopwatch total;
  // The splatter's sums and the depth pass hold the screen tiles that meet the window (or the
  // whole image), the window's pixels cut out of them after the splats.
  const int w = scene.camera.width, h = scene.camera.height;
  const PixelWindow win = options.window.empty() ? PixelWindow{0, 0, w, h} : options.window;
  const PixelWindow frame = splat_frame(options.window, w, h);
  PreparedScene prepared(scene, options.filter_spec, options.filter_where, options.threads, frame);
  const Camera& camera = prepared.camera;
  const Filter& filter = *prepared.filter;
  require_splattable(filter, prepared.filter_spec, prepared.filter_where);
  const std::vector<SceneObject>& objects = prepared.objects;
  GBuffer& g = prepared.gbuffer;  // the depth pass (clouds' discs in it): mesh-depth visibility, and coverage
  // The window's pixels that see a face: the depth pass counted its frame's, which past a
  // window holds the margin to the splatter's tiles too.
  uint64_t covered = prepared.raster_stats.pixels;
  if (win != frame) {
    covered = 0;
    for (int y = win.y0; y < win.y1; ++y)
      for (int x = win.x0; x < win.x1; ++x) covered += g.face_at(x, y) >= 0;
  }
  negate_backs(camera, objects, g, options.threads);
  SampleOptions sampling = sample_options(scene, filter, options.quiet);
  sampling.backs_seen = backs_seen(objects, g);
  // Splatting needs only the visible depth: the faces seen go now, not after the render.
  std::vector<int32_t>().swap(g.face);
  std::vector<ScreenFace>().swap(g.faces);

  SplatOptions so = splat_options(scene, options.threads);
  // Normals for shading (and for `alpha`, whose compositing shade_splats redoes), else on request.
  const bool shaded = scene.shading.model != "none" || scene.render.normalization == Normalization::alpha;
  so.sum_normal = options.planes.normal || shaded;
  so.sum_depth = options.planes.depth;
  so.count = options.planes.count;
  so.window = options.window;
  const Rgba background{static_cast<float>(scene.background.x()), static_cast<float>(scene.background.y()),
                        static_cast<float>(scene.background.z()), 0.0f};

  // Samples stream through the splatter wave by wave (docs/design.md section 5, steps 1-5), so they are
  // never all held: the render keeps one set of per-pixel sums and one wave of samples.
  Stopwatch sample_clock;
  // A window's render samples the faces whose splats may reach it (face_reaches_window). The
  // off-screen tests of texel squares stay the whole image's: narrowed to the window's tiles they
  // dropped squares whose splats reached it (bunny-text at 2048^2, windows of 512).
  sampling.window = options.window;
  sampling.budget = sample_budget(static_cast<uint64_t>(win.width()) * win.height());
  sampling.face_reach = splat_face_reach(filter);
  SurfaceSamples samples;  // its maps are filled before each wave is splatted
  Stopwatch sums_clock;    // the splatter's per-pixel sums are the splat stage's
  Splatter splatter(filter, samples.maps, g.depth, w, h, so);
  double splat_seconds = sums_clock.seconds();
  uint64_t splat_count = 0;
  stream_surface_samples(objects, camera, sampling, options.threads, samples,
                         [&](std::span<const std::span<const Splat>> parts) {
                           Stopwatch clock;
                           for (const auto& part : parts) splat_count += part.size();
                           splatter.add(parts);
                           splat_seconds += clock.seconds();
                         });
  auto to_splatter = [&](std::span<const std::span<const Splat>> parts) {
    Stopwatch clock;
    for (const auto& part : parts) splat_count += part.size();
    splatter.add(parts);
    splat_seconds += clock.seconds();
  };
  stream_surfels(objects, camera, sampling, options.threads, samples.maps, samples.counts, to_splatter);
  Stopwatch finish_clock;
  SplatResult sr = splatter.finish(background);
  for (float& d : g.depth) d = std::abs(d);  // negate_backs undone
  splat_seconds += finish_clock.seconds();
  const double sample_seconds = sample_clock.seconds() - splat_seconds;

  Stopwatch shade_clock;
  SceneRender out;
  out.color = std::move(sr.color);
  out.depth = std::move(sr.depth);  // sum w d / sum w: where the splats put the surface
  out.normal = std::move(sr.normal);
  out.weight = std::move(sr.weight);
  out.count = std::move(sr.count);
  out.landed = std::move(sr.landed);
  out.guarded = std::move(sr.guarded_mask);
  // The partition of unity where it should hold: covered pixels more than 4 px from a coverage
  // or depth edge (the boundary band of compare and the studies), and the share whose weight is
  // within 0.05 of 1. The distance is measured over the frame, the pixels counted in the window.
  std::vector<float> edge_distance = depth_boundary_distance(g.depth, frame.width(), frame.height());
  std::vector<float> visible = std::move(g.depth);
  if (win != frame) {
    const PixelWindow in_frame = relative_to(win, frame);
    crop_planes(out, in_frame, frame.width());
    edge_distance = cropped(edge_distance, in_frame, frame.width());
    visible = cropped(visible, in_frame, frame.width());
  }
  if (shaded) shade_splats(scene, camera, win, background, so.threads, out);  // `none` returns the color
  const double shade_seconds = shade_clock.seconds();

  uint64_t made = 0;
  for (const SampleCounts& c : samples.counts) made += c.made;
  double weight_sum = 0;
  uint64_t weighted = 0;
  for (size_t i = 0; i < out.weight.size(); ++i)
    if (out.landed[i]) weight_sum += out.weight[i], ++weighted;
  uint64_t interior = 0, interior_near_one = 0;
  for (size_t i = 0; i < edge_distance.size(); ++i)
    if (std::isfinite(visible[i]) && edge_distance[i] > kInteriorBand) {
      ++interior;
      interior_near_one += std::abs(out.weight[i] - 1.0f) <= 0.05f;
    }
  out.stats = {{"mapping", "forward"},
               {"filter", filter.to_string()},
               {"visibility", to_string(scene.render.visibility)},
               {"normalization", to_string(scene.render.normalization)},
               {"depth_tolerance", scene.render.depth_tolerance},
               {"min_weight", scene.render.min_weight},
               {"splat_support", to_string(scene.render.splat_support)},
               {"forward_levels", to_string(scene.render.forward_levels)},
               {"forward_pyramid_used", sampling.pyramid},
               {"lod_footprint", sampling.lod_footprint},
               {"splats_clipped", sr.clipped},
               {"splats_cut_to_face", sr.cut_to_face},
               {"size", {win.width(), win.height()}},
               {"threads", so.threads},
               {"pixels", static_cast<uint64_t>(win.width()) * win.height()},
               {"pixels_covered", covered},
               {"pixels_with_weight", weighted},
               {"mean_weight", weighted ? weight_sum / weighted : 0.0},
               {"interior_weight",
                {{"band_px", kInteriorBand},
                 {"pixels", interior},
                 {"within_0.05", interior ? static_cast<double>(interior_near_one) / interior : 0.0}}},
               {"samples", made},
               {"splats", splat_count},
               {"splats_out_of_view", sr.out_of_view},
               {"kernel_evaluations", sr.kernel_evaluations},
               {"guarded_pixels", sr.guarded},
               {"objects", object_sample_stats(objects, samples.counts)},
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
