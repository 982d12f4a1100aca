#include "splat/gaussians/render_gaussians.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>

#include "core/base/files.hpp"
#include "core/base/parallel.hpp"
#include "core/base/progress.hpp"
#include "core/image/color.hpp"
#include "mesh/data/triangle_mesh.hpp"
#include "mesh/io/gaussian_cloud.hpp"
#include "splat/gaussians/composite_affine.hpp"
#include "splat/gaussians/composite_rays.hpp"
#include "splat/gaussians/gaussian_filter.hpp"
#include "splat/gaussians/project_gaussians.hpp"
#include "splat/gaussians/tile_lists.hpp"

namespace splat {

namespace {

constexpr int kTile = kGaussianTile;

struct Prepared {
  Camera camera;
  GaussianFilter filter;
  GaussianModel model = GaussianModel::affine;
  std::vector<Projected> gaussians;
  std::vector<WorldGaussian> world;  ///< the ray model: each Gaussian's, as `gaussians`; else empty
  std::vector<uint32_t> order;       ///< the compositing order: by depth, ties by index
  Vec3 background;
  size_t read = 0, culled = 0;
  double project_seconds = 0;  ///< of the preparation: the projection and harmonics alone
};

Prepared prepare(const Scene& scene, const GaussianFilter& filter, int threads) {
  // The scene's background is linear, as every colour of a scene file; the composite is in
  // display values, so the background is sRGB-encoded into them.
  const Vec3 background(linear_to_srgb(static_cast<float>(scene.background.x())),
                        linear_to_srgb(static_cast<float>(scene.background.y())),
                        linear_to_srgb(static_cast<float>(scene.background.z())));
  const GaussianModel model = scene.render.gaussian_model;
  if (model == GaussianModel::ray && filter.kind == GaussianFilterKind::analytic)
    usage_error(
        scene.file + ":/render/gaussian_model",
        "analytic integrates the affine model's splat over the pixel, which the ray model has in no "
        "closed form: render it on the affine model, or take jacobian (the pixel's variance, on either)");
  Prepared p{Camera(scene.camera, scene.file + ":/camera"), filter, model, {}, {}, {}, background};
  const Camera& cam = p.camera;
  const bool rays = model == GaussianModel::ray;
  for (const ObjectDesc& o : scene.objects) {
    const GaussianCloud g = read_gaussians(o.gaussians.file);
    p.read += g.size();
    ProjectionFrame frame;
    frame.object_rotation = rotation_from_degrees(o.rotate_deg);
    frame.object_scale = o.scale, frame.translate = o.translate;
    frame.camera_rotation = cam.rotation(), frame.eye = scene.camera.eye;
    frame.fx = cam.focal_x(), frame.fy = cam.focal(), frame.cx = cam.cx(), frame.cy = cam.cy();
    frame.near = cam.spec().near, frame.width = cam.width(), frame.height = cam.height();
    frame.filter = filter, frame.rays = rays;
    // Each Gaussian projected into its own slot, in parallel; the culled ones dropped after, in order.
    const size_t base = p.gaussians.size();
    const bool world = rays;
    p.gaussians.resize(base + g.size());
    if (world) p.world.resize(base + g.size());
    Projected* const slots = p.gaussians.data() + base;
    WorldGaussian* const world_slots = world ? p.world.data() + base : nullptr;
    std::vector<uint8_t> kept(g.size(), 0);
    const Stopwatch projecting;
    in_arena(threads, [&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, g.size(), 1024), [&](const auto& range) {
        project_gaussians(g, frame, range.begin(), range.end(), slots, world_slots, kept.data());
      });
    });
    p.project_seconds += projecting.seconds();
    size_t end = base;
    for (size_t i = 0; i < g.size(); ++i)
      if (kept[i]) {
        if (world) p.world[end] = p.world[base + i];
        p.gaussians[end++] = slots[i];
      } else {
        ++p.culled;
      }
    p.gaussians.resize(end);
    if (world) p.world.resize(end);
  }
  p.order.resize(p.gaussians.size());
  std::iota(p.order.begin(), p.order.end(), 0u);
  std::sort(p.order.begin(), p.order.end(), [&](uint32_t a, uint32_t b) {
    const double da = p.gaussians[a].depth, db = p.gaussians[b].depth;
    return da < db || (da == db && a < b);
  });
  return p;
}

// The splat's response at screen position `x` (a sample of the reference's supersampling), with
// its opacity: o exp(-1/2 d^T Q d).
double response(const Prepared& p, uint32_t i, const Vec2& x) {
  const Projected& g = p.gaussians[i];
  const Vec2 d = x - g.mean;
  const double power = -0.5 * d.dot(g.conic * d);
  return power > 0 ? 0 : g.opacity * std::exp(power);
}

struct Composite {
  Vec3 color = Vec3::Zero();
  double transmittance = 1;
  float depth = std::numeric_limits<float>::infinity();  ///< of the first Gaussian that contributed
};

// Front to back over the tile's Gaussians at the screen position x; `pairs` counts the
// Gaussians evaluated.
Composite composite(const Prepared& p, const std::vector<uint32_t>& list, const Vec2& x, int px, int py,
                    uint64_t& pairs) {
  Composite out;
  for (uint32_t i : list) {
    const Projected& g = p.gaussians[i];
    if (px < g.x0 || px >= g.x1 || py < g.y0 || py >= g.y1) continue;
    ++pairs;
    const double alpha = std::min(0.99, response(p, i, x));
    if (alpha < 1.0 / 255) continue;
    const double next = out.transmittance * (1 - alpha);
    if (next < 1e-4) break;
    if (!std::isfinite(out.depth)) out.depth = static_cast<float>(g.depth);
    out.color += g.color.cast<double>() * (alpha * out.transmittance);
    out.transmittance = next;
  }
  return out;
}

// The background as the compositors take it.
std::array<float, 3> background_of(const Prepared& p) {
  return {static_cast<float>(p.background.x()), static_cast<float>(p.background.y()),
          static_cast<float>(p.background.z())};
}

// A compositor's image (AffineComposite, RayComposite) as the scene's render, with the counts.
template <class C>
SceneRender as_scene_render(const Prepared& p, C&& c) {
  SceneRender r;
  r.color = std::move(c.color);
  r.depth = std::move(c.depth);
  r.normal.assign(r.depth.size(), Vec3f::Zero());
  r.stats["gaussians"] = {{"read", p.read},
                          {"culled", p.culled},
                          {"drawn", p.gaussians.size()},
                          {"tile_lists", c.tile_lists},
                          {"pairs", c.pairs}};
  return r;
}

// The affine model's render of `p` at the pixels' centres (composite_affine.hpp): its splat, or
// (analytic) its integral over the pixel.
SceneRender render_affine(const Prepared& p, int threads, const PixelWindow& window, bool quiet) {
  const AffineResponse response =
      p.filter.kind == GaussianFilterKind::analytic ? AffineResponse::pixel_integral : AffineResponse::splat;
  std::vector<AffineGaussian> gs(p.order.size());
  in_arena(threads, [&] {
    tbb::parallel_for(size_t{0}, p.order.size(), [&](size_t k) {
      const Projected& q = p.gaussians[p.order[k]];
      gs[k] = {q.mean.x(),
               q.mean.y(),
               static_cast<float>(q.conic(0, 0)),
               static_cast<float>(q.conic(0, 1) + q.conic(1, 0)),
               static_cast<float>(q.conic(1, 1)),
               static_cast<float>(q.opacity),
               q.color.x(),
               q.color.y(),
               q.color.z(),
               static_cast<float>(q.depth),
               affine_reach(q.opacity),
               q.x0,
               q.y0,
               q.x1,
               q.y1};
      if (response == AffineResponse::pixel_integral) {
        AffineGaussian& g = gs[k];
        g.e11 = static_cast<float>(q.axes(0, 0)), g.e12 = static_cast<float>(q.axes(0, 1));
        g.e21 = static_cast<float>(q.axes(1, 0)), g.e22 = static_cast<float>(q.axes(1, 1));
        g.s1 = static_cast<float>(q.sigma.x()), g.s2 = static_cast<float>(q.sigma.y());
        pixel_integral_bound(g);
      }
    });
  });
  const std::array<float, 3> background = background_of(p);
  return as_scene_render(p, composite_affine(gs, response, p.camera.width(), p.camera.height(), window,
                                             background.data(), threads, quiet));
}

// The Gaussians of `p` in compositing order as the ray compositor takes them.
std::vector<RayGaussian> ray_gaussians(const Prepared& p, int threads) {
  std::vector<RayGaussian> gs(p.order.size());
  const Vec3 eye = p.camera.spec().eye;
  in_arena(threads, [&] {
    tbb::parallel_for(size_t{0}, p.order.size(), [&](size_t k) {
      const uint32_t i = p.order[k];
      const Projected& q = p.gaussians[i];
      const WorldGaussian& w = p.world[i];
      const Mat3& v = w.cov;
      gs[k] = {w.mean - eye, {v(0, 0), v(1, 1), v(2, 2), v(0, 1), v(0, 2), v(1, 2)},
               q.opacity,    w.least_power,
               q.color.x(),  q.color.y(),
               q.color.z(),  static_cast<float>(q.depth),
               q.x0,         q.y0,
               q.x1,         q.y1};
    });
  });
  return gs;
}

// The ray model's render of `p` (composite_rays.hpp), under its filter's variance and compensation.
SceneRender render_rays(const Prepared& p, int threads, const PixelWindow& window, bool quiet) {
  const std::vector<RayGaussian> gs = ray_gaussians(p, threads);
  const std::array<float, 3> background = background_of(p);
  const double variance = p.filter.kind == GaussianFilterKind::none ? 0 : p.filter.variance;
  return as_scene_render(p, composite_rays(gs, p.camera, {variance, p.filter.compensate}, window,
                                           background.data(), threads, quiet));
}

// The ray model's reference: the mean of n x n renders of the Gaussians as they are, each
// pixel's ray through one of its strata's centres.
SceneRender reference_rays(const Prepared& p, int n, int threads, const PixelWindow& window) {
  std::vector<RayGaussian> gs = ray_gaussians(p, threads);
  const std::array<float, 3> background = background_of(p);
  RayComposite sum;
  for (int b = 0; b < n; ++b)
    for (int a = 0; a < n; ++a) {
      const RayOptions o{0, false, Vec2((a + 0.5) / n - 0.5, (b + 0.5) / n - 0.5)};
      RayComposite c = composite_rays(gs, p.camera, o, window, background.data(), threads, true);
      if (a == 0 && b == 0) {
        sum = std::move(c);
        continue;
      }
      for (int y = 0; y < sum.color.height(); ++y)
        for (int x = 0; x < sum.color.width(); ++x) {
          Rgba& s = sum.color.at(x, y);
          const Rgba& d = c.color.at(x, y);
          s.r += d.r, s.g += d.g, s.b += d.b, s.a += d.a;
        }
      for (size_t i = 0; i < sum.depth.size(); ++i) sum.depth[i] = std::min(sum.depth[i], c.depth[i]);
      sum.pairs += c.pairs, sum.tile_lists += c.tile_lists;
    }
  const float k = 1.0f / static_cast<float>(n * n);
  for (int y = 0; y < sum.color.height(); ++y)
    for (int x = 0; x < sum.color.width(); ++x) {
      Rgba& s = sum.color.at(x, y);
      s.r *= k, s.g *= k, s.b *= k, s.a *= k;
    }
  return as_scene_render(p, std::move(sum));
}

// The render of `p` with `n` x `n` samples a pixel (n = 1: the pixel's centre); unless `quiet`,
// a progress line on a terminal.
SceneRender render_prepared(const Prepared& p, int n, int threads, const PixelWindow& window, bool quiet) {
  if (n == 1)
    return p.model == GaussianModel::ray ? render_rays(p, threads, window, quiet)
                                         : render_affine(p, threads, window, quiet);
  if (p.model == GaussianModel::ray) return reference_rays(p, n, threads, window);
  // n x n samples a pixel: the reference's, whose Gaussians are the splats of `none`.
  if (!(p.filter.kind == GaussianFilterKind::dilate || p.filter.kind == GaussianFilterKind::none))
    throw std::logic_error("Gaussians supersampled under a filter other than the splat's: " + p.filter.spec);
  const int w = p.camera.width(), h = p.camera.height();
  const int tiles_x = (w + kTile - 1) / kTile, tiles_y = (h + kTile - 1) / kTile;
  const std::vector<std::vector<uint32_t>> lists = square_tile_lists(
      p.order.size(), tiles_x, tiles_y,
      [&](size_t k, int& x0, int& y0, int& x1, int& y1) {
        const Projected& g = p.gaussians[p.order[k]];
        x0 = g.x0, y0 = g.y0, x1 = g.x1, y1 = g.y1;
      },
      [&](size_t k) { return p.order[k]; });
  const PixelWindow win = p.camera.window_or_whole(window);
  SceneRender r;  // the window's pixels alone
  r.color = Image(win.width(), win.height());
  r.depth.assign(static_cast<size_t>(win.width()) * win.height(), std::numeric_limits<float>::infinity());
  r.normal.assign(r.depth.size(), Vec3f::Zero());
  const Vec3 bg = p.background;
  std::vector<uint64_t> pairs(lists.size(), 0);
  Progress progress("render", lists.size(), quiet);
  in_arena(threads, [&] {
    tbb::parallel_for(0, tiles_x * tiles_y, [&](int t) {
      const int tx = t % tiles_x, ty = t / tiles_x;
      for (int y = std::max(ty * kTile, win.y0); y < std::min((ty + 1) * kTile, std::min(h, win.y1)); ++y)
        for (int x = std::max(tx * kTile, win.x0); x < std::min((tx + 1) * kTile, std::min(w, win.x1)); ++x) {
          Vec3 color = Vec3::Zero();
          double alpha = 0;
          float depth = std::numeric_limits<float>::infinity();
          for (int b = 0; b < n; ++b)
            for (int a = 0; a < n; ++a) {
              const Vec2 at(x + (a + 0.5) / n, y + (b + 0.5) / n);
              const Composite c = composite(p, lists[t], at, x, y, pairs[t]);
              color += c.color + c.transmittance * bg;
              alpha += 1 - c.transmittance;
              depth = std::min(depth, c.depth);
            }
          const double k = 1.0 / (n * n);
          r.color.at(x - win.x0, y - win.y0) = {
              static_cast<float>(color.x() * k), static_cast<float>(color.y() * k),
              static_cast<float>(color.z() * k), static_cast<float>(alpha * k)};
          r.depth[static_cast<size_t>(y - win.y0) * win.width() + (x - win.x0)] = depth;
        }
      progress.tick();
    });
  });
  uint64_t pair_count = 0, listed = 0;
  for (size_t t = 0; t < lists.size(); ++t) pair_count += pairs[t], listed += lists[t].size();
  r.stats["gaussians"] = {{"read", p.read},
                          {"culled", p.culled},
                          {"drawn", p.gaussians.size()},
                          {"tile_lists", listed},
                          {"pairs", pair_count}};
  return r;
}

}  // namespace

SceneRender render_gaussians(const Scene& scene, const SceneRenderOptions& o) {
  Stopwatch total;
  const bool given = !o.gaussian_filter_spec.empty();
  const GaussianFilter filter =
      parse_gaussian_filter(given ? o.gaussian_filter_spec : scene.render.gaussian_filter,
                            given ? o.gaussian_filter_where : scene.render.gaussian_filter_where);
  Stopwatch preparing;
  const Prepared p = prepare(scene, filter, o.threads);
  const double prepare_seconds = preparing.seconds();
  Stopwatch compositing;
  SceneRender r = render_prepared(p, 1, o.threads, o.window, o.quiet);
  const double composite_seconds = compositing.seconds();
  r.stats["filter"] = filter.spec;
  r.stats["gaussian_model"] = to_string(p.model);
  r.stats["mapping"] = "gaussians";
  r.stats["threads"] = resolve_threads(o.threads);
  r.stats["seconds"] = {{"prepare", prepare_seconds},
                        {"project", p.project_seconds},
                        {"composite", composite_seconds},
                        {"total", total.seconds()}};
  return r;
}

SceneRender reference_gaussians(const Scene& scene, int n, int threads, const PixelWindow& window) {
  const Prepared p = prepare(scene, parse_gaussian_filter("none", "reference"), threads);
  return render_prepared(p, n, threads, window, true);
}

}  // namespace splat
