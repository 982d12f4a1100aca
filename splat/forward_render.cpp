/// Forward mapping of a scene (DESIGN section 5). Each triangle is rasterized in texture space at
/// texel resolution with the top-left rule (so a chart's shared edges give each texel once);
/// every covered texel center becomes a surface sample: position and normal by barycentric
/// interpolation, the texel's color, the face's tangent frame T = dp/du. It is projected,
/// x_k = pi(p_k), with A_k = D pi(p_k) T and J_k = A_k^-1, and splatted; samples behind the near
/// plane, back-facing, with a degenerate A_k or out of view are culled and counted by cause.

#include <limits>

#include <tbb/parallel_for.h>

#include "files.hpp"
#include "filter_registry.hpp"
#include "footprint.hpp"
#include "parallel.hpp"
#include "raster.hpp"
#include "scene_objects.hpp"
#include "scene_render.hpp"
#include "shading.hpp"
#include "splatter.hpp"

namespace splat {

namespace {

struct SampleCounts {
  uint64_t made = 0, behind = 0, back_facing = 0, degenerate = 0, outside_texture = 0, footprint_caps = 0;
};

}  // namespace

SceneRender render_scene_forward(const Scene& scene, const SceneRenderOptions& options) {
  Stopwatch total;
  PreparedScene prepared(scene, options.filter_spec, options.filter_where);
  const Camera& camera = prepared.camera;
  const Filter& filter = *prepared.filter;
  if (!is_splattable(filter))
    usage_error(prepared.filter_where,
                "'{}' is backward only; forward mapping splats jsinc, jsinc-aniso, ewa, tent or box",
                prepared.filter_spec);
  const std::vector<SceneObject>& objects = prepared.objects;
  const GBuffer& g = prepared.gbuffer;  // the depth pass: mesh-depth visibility, and coverage

  const double max_footprint = splat_max_footprint(filter);
  // The memory budget: every texel of every chart becomes a sample (56 bytes each). The UV
  // area in texels, counted before anything is made, says how many there will be.
  constexpr double kMaxSamples = 64e6;
  double expected = 0;
  for (const SceneObject& o : objects)
    for (size_t f = 0; f < o.mesh.face_count(); ++f) {
      const Vec2 a = uv_to_texel(o.mesh.uvs[f][0], o.texture.width(), o.texture.height());
      const Vec2 b = uv_to_texel(o.mesh.uvs[f][1], o.texture.width(), o.texture.height());
      const Vec2 c = uv_to_texel(o.mesh.uvs[f][2], o.texture.width(), o.texture.height());
      expected += 0.5 * std::abs((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
    }
  if (expected > kMaxSamples)
    input_error(
        scene.file,
        "forward mapping would make {:.0f}M surface samples (one per texel of every chart), more than the "
        "budget of {:.0f}M: lower the texture size or the uv scale",
        expected / 1e6, kMaxSamples / 1e6);
  Stopwatch sample_clock;
  std::vector<Splat> splats;
  std::vector<DepthPlane> planes;
  std::vector<SampleCounts> counts(objects.size());
  const Mat3 k = camera.k();
  for (size_t o = 0; o < objects.size(); ++o) {
    const TriangleMesh& mesh = objects[o].mesh;
    const Texture& texture = objects[o].texture;
    const TextureLevel& level = texture.level(0);
    const int tw = texture.width(), th = texture.height();
    SampleCounts& c = counts[o];
    for (size_t f = 0; f < mesh.face_count(); ++f) {
      const Vec3 p0 = mesh.corner(f, 0), p1 = mesh.corner(f, 1), p2 = mesh.corner(f, 2);
      const Vec2 u0 = uv_to_texel(mesh.uvs[f][0], tw, th), u1 = uv_to_texel(mesh.uvs[f][1], tw, th),
                 u2 = uv_to_texel(mesh.uvs[f][2], tw, th);
      Mat2 du;
      du << u1 - u0, u2 - u0;
      if (!(std::abs(du.determinant()) > 1e-12)) continue;  // no texels: a degenerate chart triangle
      const Mat2 du_inv = du.inverse();
      const Eigen::Matrix<double, 3, 2> tangent = tangent_frame(mesh, f, tw, th);
      // Inverse depth on screen: 1/d = 1^T M^-1 (x, y, 1), M = K [P0 P1 P2] (camera space).
      Mat3 m;
      m << k * camera.to_camera(p0), k * camera.to_camera(p1), k * camera.to_camera(p2);
      const bool plane_ok = std::abs((m / m.cwiseAbs().maxCoeff()).determinant()) > 1e-14;
      const Vec3 inv_depth = plane_ok ? Vec3(Vec3::Ones().transpose() * m.inverse()) : Vec3::Zero();
      const int32_t plane_index = static_cast<int32_t>(planes.size());
      planes.push_back({static_cast<float>(inv_depth.x()), static_cast<float>(inv_depth.y()),
                        static_cast<float>(inv_depth.z())});
      const Vec3 face_normal = (p1 - p0).cross(p2 - p0);
      const int i_lo = static_cast<int>(std::floor(std::min({u0.x(), u1.x(), u2.x()}))) - 1;
      const int i_hi = static_cast<int>(std::ceil(std::max({u0.x(), u1.x(), u2.x()}))) + 1;
      const int j_lo = static_cast<int>(std::floor(std::min({u0.y(), u1.y(), u2.y()}))) - 1;
      const int j_hi = static_cast<int>(std::ceil(std::max({u0.y(), u1.y(), u2.y()}))) + 1;
      for_each_covered_pixel_in(u0, u1, u2, i_lo, j_lo, i_hi, j_hi, [&](int i, int j) {
        ++c.made;
        const Vec2 uk(i + 0.5, j + 0.5);
        const int ri = resolve_index(i, tw, texture.address()), rj = resolve_index(j, th, texture.address());
        if (ri < 0 || rj < 0) {  // border addressing: there is no texel here
          ++c.outside_texture;
          return;
        }
        const Vec2 ab = du_inv * (uk - u0);  // barycentrics (1 - a - b, a, b), affine in texture space
        const Vec3 lambda(1 - ab.x() - ab.y(), ab.x(), ab.y());
        const Vec3 p = lambda[0] * p0 + lambda[1] * p1 + lambda[2] * p2;
        const Vec3 pc = camera.to_camera(p);
        if (-pc.z() < camera.spec().near) {
          ++c.behind;
          return;
        }
        if (face_normal.dot(scene.camera.eye - p) <= 0) {
          ++c.back_facing;
          return;
        }
        const Mat2 a = camera.projection_jacobian(p) * tangent;  // A = D pi T: pixels per texel
        if (!(std::abs(a.determinant()) > 1e-12) || !a.allFinite()) {
          ++c.degenerate;
          return;
        }
        bool clamped = false;
        const Mat2 jac = clamp_footprint(a.inverse(), max_footprint, &clamped);
        c.footprint_caps += clamped;
        const Vec3 h = k * pc;
        Vec3 n =
            lambda[0] * mesh.normals[f][0] + lambda[1] * mesh.normals[f][1] + lambda[2] * mesh.normals[f][2];
        n = n.norm() > 0 ? Vec3(n.normalized()) : Vec3(face_normal.normalized());
        Splat s{};
        s.x = static_cast<float>(h.x() / h.z()), s.y = static_cast<float>(h.y() / h.z());
        s.j11 = static_cast<float>(jac(0, 0)), s.j12 = static_cast<float>(jac(0, 1));
        s.j21 = static_cast<float>(jac(1, 0)), s.j22 = static_cast<float>(jac(1, 1));
        s.color = level.at(ri, rj);
        s.nx = static_cast<float>(n.x()), s.ny = static_cast<float>(n.y()), s.nz = static_cast<float>(n.z());
        s.face = plane_ok ? plane_index : -1;
        splats.push_back(s);
      });
    }
  }
  const double sample_seconds = sample_clock.seconds();

  const int w = camera.width(), h = camera.height();
  SplatOptions so;
  so.visibility = scene.render.visibility == "fuzzy"  ? Visibility::fuzzy
                  : scene.render.visibility == "none" ? Visibility::none
                                                      : Visibility::mesh_depth;
  so.normalization = scene.render.normalization == "none"    ? Normalization::none
                     : scene.render.normalization == "alpha" ? Normalization::alpha
                                                             : Normalization::normalize;
  so.depth_tolerance = scene.render.depth_tolerance;
  so.threads = resolve_threads(options.threads);
  const Rgba background{static_cast<float>(scene.background.x()), static_cast<float>(scene.background.y()),
                        static_cast<float>(scene.background.z()), 0.0f};
  Stopwatch splat_clock;
  SplatResult sr = splat_all(filter, splats, planes, g.depth, w, h, background, so);
  const double splat_seconds = splat_clock.seconds();

  // Deferred shading with the splatted normals, identical to the backward renderer's.
  Stopwatch shade_clock;
  SceneRender out;
  out.color = std::move(sr.color);
  out.depth = g.depth;
  out.normal = sr.normal;
  out.weight = std::move(sr.weight);
  out.count = std::move(sr.count);
  out.guarded = std::move(sr.guarded_mask);
  const Mat3 k_inv = k.inverse();
  Mat3 to_world;  // camera -> world rotation, from the camera's own map
  for (int c = 0; c < 3; ++c) to_world.col(c) = camera.to_camera(scene.camera.eye + Vec3::Unit(c));
  to_world.transposeInPlace();
  tbb::task_arena arena(so.threads);
  arena.execute([&] {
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
          const Rgba s = shade(surface, out.normal[i], to_viewer, scene.shading);
          c = {alpha * s.r + (1 - alpha) * background.r, alpha * s.g + (1 - alpha) * background.g,
               alpha * s.b + (1 - alpha) * background.b, alpha};
        } else {
          c = shade(c, out.normal[i], to_viewer, scene.shading);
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
               {"size", {w, h}},
               {"threads", so.threads},
               {"pixels", static_cast<uint64_t>(w) * h},
               {"pixels_covered", prepared.raster_stats.pixels},
               {"pixels_with_weight", weighted},
               {"mean_weight", weighted ? weight_sum / weighted : 0.0},
               {"samples", made},
               {"splats", splats.size()},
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
