#include "splat/reference/reference.hpp"

#include <array>
#include <cmath>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/base/hash.hpp"
#include "core/base/memory_budget.hpp"
#include "core/base/parallel.hpp"
#include "core/base/progress.hpp"
#include "mesh/raster/raster.hpp"
#include "mesh/raster/surfel_raster.hpp"
#include "splat/backward/mesh_map.hpp"
#include "splat/gaussians/render_gaussians.hpp"
#include "splat/scene/scene_objects.hpp"
#include "splat/scene/shading.hpp"
#include "splat/scene/surface_point.hpp"

namespace splat {

namespace {

// Deterministic jitter of stratum k inside its cell.
double stratum_jitter(uint32_t k) {
  return unit_from_hash(hash32(k));
}

const char* pixel_name(PixelFilter p) {
  return p == PixelFilter::gaussian ? "gaussian(sigma=0.5)" : p == PixelFilter::lanczos3 ? "lanczos3" : "box";
}

}  // namespace

namespace {

// Where N x N samples cannot resolve the texture at level 0: more than N texels per pixel along
// the longer screen axis (|J| columns, Eq. 2); 1 there, else 0.
std::vector<float> undersampled_pixels(const PreparedScene& prepared,
                                       const std::vector<std::pair<int, int>>& sizes, int n) {
  const GBuffer& center = prepared.gbuffer;
  const PixelWindow& f = center.frame;
  std::vector<float> undersampled(static_cast<size_t>(f.width()) * f.height(), 0.0f);
  const std::vector<Homography> maps = face_homographies(center, prepared.meshes, sizes);
  for (size_t obj = 0; obj < prepared.objects.size(); ++obj) {
    const MeshScreenMap map(center, maps, static_cast<int>(obj));
    std::vector<TexelQuery> q(f.width());
    for (int y = f.y0; y < f.y1; ++y) {
      map.map_span(y, f.x0, f.x1, q.data());
      for (int x = 0; x < f.width(); ++x)
        if (q[x].valid && std::max(q[x].jacobian.col(0).norm(), q[x].jacobian.col(1).norm()) > n)
          undersampled[center.index(f.x0 + x, y)] = 1.0f;
    }
  }
  return undersampled;
}

// One stratum's pass: each pixel of the shifted camera's G-buffer g shaded at its center through
// the exact map, the texture reconstructed there; where a surfel's disc is nearer (s), its color
// shaded at its normal; the background where nothing is hit.
void shade_stratum(const Scene& scene, const PreparedScene& prepared, const GBuffer& g, const SurfelRaster& s,
                   const Camera& camera, const std::vector<Homography>& maps,
                   const SupersampleFilter& sampler, const Rgba& background, int threads, Image& samples) {
  const PixelWindow& frame = g.frame;  // the samples' pixels, in the image's coordinates
  const Mat3 k_inv = camera.k().inverse();
  Mat3 to_world;  // camera -> world rotation, from the camera's own map
  for (int c = 0; c < 3; ++c) to_world.col(c) = camera.to_camera(scene.camera.eye + Vec3::Unit(c));
  to_world.transposeInPlace();
  in_arena(threads, [&] {
    tbb::parallel_for(frame.y0, frame.y1, [&](int y) {
      for (int x = frame.x0; x < frame.x1; ++x) {
        const int32_t f = g.face_at(x, y);
        const size_t i = g.index(x, y);
        Rgba& sample = samples.data()[i];
        if (!s.depth.empty() && s.surfel[i] >= 0 && !(g.depth[i] <= s.depth[i])) {
          const PointCloud& cloud = prepared.objects[s.object[i]].cloud;
          const Vec3f& albedo = cloud.color[s.surfel[i]];
          const Vec3 to_viewer = -(to_world * (k_inv * Vec3(x + 0.5, y + 0.5, 1))).normalized();
          Rgba c = shade({albedo.x(), albedo.y(), albedo.z(), 1}, cloud.normal[s.surfel[i]], to_viewer,
                         scene.shading);
          c.a = 1.0f;
          sample = c;
          continue;
        }
        if (f < 0) {
          sample = background;
          continue;
        }
        const Vec2 p(x + 0.5, y + 0.5);  // in the shifted camera's pixels
        const Homography::Mapped m = maps[f].map(p);
        const ScreenFace& sf = g.faces[f];
        const SceneObject& obj = prepared.objects[sf.object];
        if (!(m.w > 0) || !m.u.allFinite()) {
          sample = background;
          continue;
        }
        const SurfacePoint sp = surface_point(obj.mesh, sf.face, g.barycentrics(f, p), scene.camera.eye);
        Rgba texel = sampler.reconstruct(obj.texture, m.u);
        if (obj.mesh.has_colors()) texel = vertex_colored(texel, sp.color);
        Rgba c = shade(texel, sp.normal, sp.to_viewer, scene.shading);
        c.a = 1.0f;
        sample = c;
      }
    });
  });
}

// The separable pixel filter's sums over every stratum, in double: a sample at offset o from
// pixel x's center reaches pixel x + k with weight f(k + o), k in [-reach, reach].
class PixelFilterSums {
 public:
  PixelFilterSums(int width, int height, const SupersampleFilter& sampler)
      : m_w(width),
        m_h(height),
        m_sampler(sampler),
        m_reach(static_cast<int>(std::ceil(sampler.pixel_radius() + 0.5))),
        m_sum_wc(static_cast<size_t>(width) * height, {0, 0, 0, 0}),
        m_rows(m_sum_wc.size()),
        m_sum_w(m_sum_wc.size(), 0.0),
        m_rows_w(m_sum_wc.size()) {}

  // Adds one stratum's samples, taken at `offset` from the pixel centers: rows, then columns.
  void add(const Image& samples, const Vec2& offset, int threads) {
    const int w = m_w, h = m_h, reach = m_reach, taps = 2 * m_reach + 1;
    double wx[16], wy[16];
    for (int t = 0; t < taps; ++t) {
      // Sample of pixel x + t - reach lies at offset (t - reach) + o from pixel x's center.
      wx[t] = m_sampler.pixel_weight(t - reach + offset.x());
      wy[t] = m_sampler.pixel_weight(t - reach + offset.y());
    }
    in_arena(threads, [&] {
      tbb::parallel_for(0, h, [&](int y) {
        for (int x = 0; x < w; ++x) {
          std::array<double, 4> acc{0, 0, 0, 0};
          double wsum = 0;
          for (int t = 0; t < taps; ++t) {
            const int sx = x + t - reach;
            if (sx < 0 || sx >= w) continue;
            const Rgba& c = samples.at(sx, y);
            for (int ch = 0; ch < 4; ++ch) acc[ch] += wx[t] * c[ch];
            wsum += wx[t];
          }
          m_rows[static_cast<size_t>(y) * w + x] = acc;
          m_rows_w[static_cast<size_t>(y) * w + x] = wsum;
        }
      });
      tbb::parallel_for(0, h, [&](int y) {
        for (int x = 0; x < w; ++x) {
          const size_t i = static_cast<size_t>(y) * w + x;
          for (int t = 0; t < taps; ++t) {
            const int sy = y + t - reach;
            if (sy < 0 || sy >= h) continue;
            const size_t s = static_cast<size_t>(sy) * w + x;
            for (int ch = 0; ch < 4; ++ch) m_sum_wc[i][ch] += wy[t] * m_rows[s][ch];
            m_sum_w[i] += wy[t] * m_rows_w[s];
          }
        }
      });
    });
  }

  // sum w c / sum w per pixel (0 where no weight reached).
  Image resolve() const {
    Image color(m_w, m_h, Image::Uninitialized{});
    for (size_t i = 0; i < m_sum_w.size(); ++i)
      for (int ch = 0; ch < 4; ++ch)
        color.data()[i][ch] = static_cast<float>(m_sum_w[i] != 0 ? m_sum_wc[i][ch] / m_sum_w[i] : 0.0);
    return color;
  }

 private:
  int m_w, m_h;
  const SupersampleFilter& m_sampler;
  int m_reach;
  std::vector<std::array<double, 4>> m_sum_wc, m_rows;
  std::vector<double> m_sum_w, m_rows_w;
};

}  // namespace

namespace {

// A Gaussian scene's reference (render_gaussians.hpp): n x n samples a pixel at the strata's
// centres, the box pixel, each sample composited through the same Gaussians without a filter.
ReferenceRender gaussian_reference(const Scene& scene, const ReferenceOptions& o) {
  Stopwatch total;
  SceneRender r = reference_gaussians(scene, o.spp, o.threads, o.window);
  ReferenceRender out;
  out.description =
      fmt::format("spp={} pixel=box (Gaussians: strata centres, no screen-space filter)", o.spp);
  out.color = std::move(r.color);
  out.depth = std::move(r.depth);
  out.covered.resize(out.depth.size());
  for (size_t i = 0; i < out.covered.size(); ++i) out.covered[i] = std::isfinite(out.depth[i]);
  out.undersampled.assign(out.depth.size(), 0.0f);  // the window's, as reference_gaussians renders
  out.stats = {{"reference", out.description},           {"size", {out.color.width(), out.color.height()}},
               {"threads", resolve_threads(o.threads)},  {"spp", o.spp},
               {"gaussians", r.stats["gaussians"]},      {"undersampled_pixels", 0},
               {"seconds", {{"total", total.seconds()}}}};
  if (!o.window.empty()) {
    out.stats["window"] = {o.window.x0, o.window.y0, o.window.x1, o.window.y1};
    out.stats["image_size"] = {scene.camera.width, scene.camera.height};
  }
  return out;
}

}  // namespace

ReferenceRender render_reference(const Scene& scene, const ReferenceOptions& o) {
  if (!o.window.empty()) require_window_inside(o.window, scene.camera.width, scene.camera.height, "window");
  if (scene.has_gaussians()) return gaussian_reference(scene, o);
  Stopwatch total;
  const int n = o.spp, threads = resolve_threads(o.threads);
  const SupersampleFilter sampler(n, o.pixel, o.reconstruction, false);
  // A window's pixels gather the strata of their neighbours within the pixel filter's reach
  // (PixelFilterSums): those are rendered too, as in the whole image.
  PixelWindow reached{0, 0, scene.camera.width, scene.camera.height};
  if (!o.window.empty()) {
    const int reach = static_cast<int>(std::ceil(sampler.pixel_radius() + 0.5));
    reached = {std::max(0, o.window.x0 - reach), std::max(0, o.window.y0 - reach),
               std::min(scene.camera.width, o.window.x1 + reach),
               std::min(scene.camera.height, o.window.y1 + reach)};
  }
  // Accumulators in double (sum w c, sum w, and the row pass's copies: 80 bytes), one pass's
  // samples and G-buffer (24), the center pass and the outputs (about 40), for the pixels rendered.
  check_memory_budget(static_cast<double>(reached.width()) * reached.height() * 144.0,
                      scene.file + ":/camera",
                      fmt::format("a {}x{} reference", reached.width(), reached.height()));
  PreparedScene prepared(scene, "", "", o.threads, reached);
  // Every plane below holds the frame's pixels (the window grown by the reach, or the image).
  const PixelWindow& frame = prepared.frame;
  const int w = frame.width(), h = frame.height();
  std::vector<std::pair<int, int>> sizes;
  for (const SceneObject& obj : prepared.objects)
    sizes.emplace_back(obj.texture.width(), obj.texture.height());
  const Rgba background{static_cast<float>(scene.background.x()), static_cast<float>(scene.background.y()),
                        static_cast<float>(scene.background.z()), 0.0f};

  ReferenceRender out;
  out.description = fmt::format("spp={} pixel={} recon={}", n, pixel_name(o.pixel),
                                o.reconstruction == Reconstruction::catmull_rom ? "catmull-rom" : "lanczos4");
  const size_t pixels = static_cast<size_t>(w) * h;
  const GBuffer& center = prepared.gbuffer;
  out.covered.resize(pixels);
  out.depth = center.depth;
  for (size_t i = 0; i < pixels; ++i) out.covered[i] = center.face[i] >= 0;
  const std::vector<const PointCloud*> clouds = object_clouds(prepared.objects);
  const SurfelRaster center_surfels = rasterize_clouds(prepared.camera, clouds, threads, reached);
  for (size_t i = 0; i < pixels && !center_surfels.depth.empty(); ++i)
    if (center_surfels.surfel[i] >= 0) {
      out.covered[i] = 1;
      out.depth[i] = std::min(out.depth[i], center_surfels.depth[i]);
    }

  out.undersampled = undersampled_pixels(prepared, sizes, n);
  for (float u : out.undersampled) out.undersampled_pixels += u > 0;

  PixelFilterSums sums(w, h, sampler);
  Image samples(w, h, Image::Uninitialized{});
  RasterStats raster_stats;
  uint64_t hits = 0, misses = 0;
  double raster_seconds = 0, sample_seconds = 0, reduce_seconds = 0;
  Progress progress("reference", static_cast<size_t>(n) * n, o.quiet);
  for (int b = 0; b < n; ++b) {
    for (int a = 0; a < n; ++a) {
      const uint32_t k = static_cast<uint32_t>(b * n + a);
      const Vec2 offset((a + stratum_jitter(2 * k)) / n - 0.5, (b + stratum_jitter(2 * k + 1)) / n - 0.5);
      Stopwatch raster_clock;
      RasterStats rs;
      const Camera shifted = prepared.camera.shifted(offset);
      const GBuffer g = rasterize(shifted, prepared.meshes, rs, 0, reached);
      const SurfelRaster surfels = rasterize_clouds(shifted, clouds, threads, reached);
      const std::vector<Homography> maps = face_homographies(g, prepared.meshes, sizes);
      raster_seconds += raster_clock.seconds();
      if (k == 0) raster_stats = rs;

      Stopwatch sample_clock;
      shade_stratum(scene, prepared, g, surfels, shifted, maps, sampler, background, threads, samples);
      for (size_t i = 0; i < pixels; ++i)
        (g.face[i] >= 0 || (!surfels.surfel.empty() && surfels.surfel[i] >= 0) ? hits : misses) += 1;
      sample_seconds += sample_clock.seconds();

      Stopwatch reduce_clock;
      sums.add(samples, offset, threads);
      reduce_seconds += reduce_clock.seconds();
      progress.tick();
    }
  }

  out.color = sums.resolve();
  if (!o.window.empty()) {
    const PixelWindow in_frame = relative_to(o.window, frame);
    out.color = out.color.cropped(in_frame);
    out.undersampled = cropped(out.undersampled, in_frame, w);
    out.covered = cropped(out.covered, in_frame, w);
    out.depth = cropped(out.depth, in_frame, w);
    out.undersampled_pixels = 0;
    for (float u : out.undersampled) out.undersampled_pixels += u > 0;
  }

  out.stats = {
      {"reference", out.description},
      {"size", {out.color.width(), out.color.height()}},
      {"threads", threads},
      {"spp", n},
      {"samples", static_cast<uint64_t>(pixels) * n * n},
      {"samples_hit", hits},
      {"samples_background", misses},
      {"undersampled_pixels", out.undersampled_pixels},
      {"faces_culled", {{"behind_near_plane", raster_stats.behind}, {"edge_on", raster_stats.edge_on}}},
      {"seconds",
       {{"setup", prepared.setup_seconds},
        {"raster", raster_seconds},
        {"sample", sample_seconds},
        {"reduce", reduce_seconds},
        {"total", total.seconds()}}}};
  if (!o.window.empty()) {
    out.stats["window"] = {o.window.x0, o.window.y0, o.window.x1, o.window.y1};
    out.stats["image_size"] = {scene.camera.width, scene.camera.height};
  }
  return out;
}

}  // namespace splat
