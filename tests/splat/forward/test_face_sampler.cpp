// The walk's bounds on a square's level (splat/forward/face_sampler.hpp, level_bounds): the
// walk skips a block of squares by them, so a bound that is wrong by any amount loses samples.

#include <doctest/doctest.h>
#include <fmt/format.h>

#include <cmath>
#include <random>

#include "splat/forward/face_sampler.hpp"
#include "splat/scene/scene.hpp"
#include "splat/scene/scene_objects.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

namespace {

// A plane of 200 x 200 units with real-world UVs (`repeats` of a 64^2 checker across it) under
// a camera `height` above it, looking down by `tilt` and along +x by `yaw`, with intrinsics
// of different focal lengths along x and y.
Scene ground(double height, double tilt, double repeats, double near) {
  return parse_scene_text(fmt::format(R"({{
    "camera": {{"eye": [0.3, {0}, 0.2], "target": [-1.5, {1}, -3], "width": 160, "height": 120,
               "fx": 130, "fy": 100, "near": {3}}},
    "shading": {{"model": "none"}},
    "objects": [{{"mesh": {{"shape": "plane", "size": [200, 200]}}, "uv": {{"scale": [{2}, {2}]}},
                 "texture": {{"procedural": "checker", "size": [64, 64]}}, "address": "wrap"}}]}})",
                                      height, height - tilt, repeats, near),
                          "ground.json");
}

}  // namespace

TEST_CASE("the bounds of a square's level hold at every point of its part in front of the near plane") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(0, 1);
  int checked = 0, minified = 0, tight = 0;
  for (const double height : {0.05, 1.0, 12.0})
    for (const double repeats : {100.0, 1000.0, 100000.0}) {
      const Scene scene = ground(height, height * 0.3, repeats, 0.05);
      const PreparedScene prepared(scene, "jsinc", "test");
      const SceneObject& object = prepared.objects[0];
      SampleOptions options;
      options.pyramid = true;
      options.lod_footprint = 8;
      sampling::JobSamples out;
      SplatList overflow;
      out.overflow = &overflow;
      SampleCounts counts;
      counts.by_level.assign(64, 0), counts.below_level0.assign(16, 0);
      sampling::FaceSampler s(prepared.camera, object, options, out, counts, false, false);
      const int levels = sample_levels(object.texture);
      for (size_t f = 0; f < object.mesh.face_count(); ++f) {
        const sampling::LevelRange range = sampling::face_levels(prepared.camera, object, f, options, levels);
        REQUIRE(s.start_face(f, levels, range.start, range.finest));
        for (int trial = 0; trial < 400; ++trial) {
          // A square about a random point of the face's chart, of a level about the point's
          // own, as the walk visits them.
          const double a = unit(rng), b = unit(rng) * (1 - a);
          const Vec2 at = s.u[0] + a * (s.u[1] - s.u[0]) + b * (s.u[2] - s.u[0]);
          const double own = s.raw_level(s.minification_at(at), at);
          if (!std::isfinite(own)) continue;
          const int level =
              std::clamp(static_cast<int>(std::floor(own)) + static_cast<int>(unit(rng) * 3) - 1, s.finest,
                         s.start_level);
          const double texel = std::ldexp(1.0, level);
          const int i = static_cast<int>(std::floor(at.x() / texel)),
                    j = static_cast<int>(std::floor(at.y() / texel));
          const sampling::FaceSampler::Corner c[4] = {s.corner(i, j, texel), s.corner(i + 1, j, texel),
                                                      s.corner(i, j + 1, texel),
                                                      s.corner(i + 1, j + 1, texel)};
          if (s.place(c) == sampling::FaceSampler::Place::behind) continue;
          const sampling::FaceSampler::LevelBounds bounds = s.level_bounds(c);
          double lo = 1e300, hi = -1e300;
          for (int k = 0; k < 44; ++k) {  // the corners (where the level peaks on a plane), then inside
            const Vec2 uc = k < 4 ? Vec2((i + k % 2) * texel, (j + k / 2) * texel)
                                  : Vec2((i + unit(rng)) * texel, (j + unit(rng)) * texel);
            const Vec3 pc = prepared.camera.to_camera(s.p[0] + s.tangent * (uc - s.u[0]));
            if (!(-pc.z() >= prepared.camera.spec().near)) continue;
            const double lambda =
                std::clamp(s.raw_level(s.minification_at(uc), uc), double(s.finest), double(s.start_level));
            lo = std::min(lo, lambda), hi = std::max(hi, lambda);
          }
          if (lo > hi) continue;
          INFO(fmt::format("height {} repeats {} level {}: level {}..{} at points, bounds {}..{}", height,
                           repeats, level, lo, hi, bounds.lo, bounds.hi));
          REQUIRE(bounds.lo <= lo + 1e-9);
          REQUIRE(bounds.hi >= hi - 1e-9);
          ++checked;
          // In view and minified, where the walk skips by the bounds: within two levels of the
          // points' range.
          if (lo > 0 && s.place(c) == sampling::FaceSampler::Place::in_view) {
            ++minified;
            tight += bounds.hi - bounds.lo < hi - lo + 2;
          }
        }
      }
    }
  MESSAGE(fmt::format(
      "{} squares checked; of {} in view and minified, {} with bounds within 2 levels of their points' range",
      checked, minified, tight));
  CHECK(checked > 2000);
  // Bounds that hold only by being loose would skip nothing: most are within two levels.
  CHECK(minified > 800);
  CHECK(tight > 0.7 * minified);
}
