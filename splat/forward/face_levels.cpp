#include "splat/forward/face_levels.hpp"

#include <algorithm>
#include <climits>
#include <cmath>

#include "splat/forward/face_chart.hpp"
#include "splat/forward/level_of_detail.hpp"

namespace splat {

namespace sampling {

double mean_level(const Texture& texture) {
  const int top = quadtree_levels(texture);
  const TextureLevel& l = texture.level(top);
  return repeats(texture) && l.width == 1 && l.height == 1 ? std::min(top, texture.first_constant_level())
                                                           : 1e9;
}

LevelRange face_levels(const Camera& camera, const SceneObject& object, size_t f,
                       const SampleOptions& options, int top) {
  if (!options.pyramid) return {};
  const bool uniform = object.texture.is_uniform();
  Vec2 chart[3];
  Eigen::Matrix<double, 3, 2> tangent;
  const OwnChart own = face_chart(object, camera, f, chart, &tangent);
  // A uniform face scaled to the screen at level 0 alone: by rows within the view, else walked
  // down from a square holding the face, its squares off screen culled.
  if (own.in_view) return {};
  if (own.single) return {std::min(own.extent, top), 0};
  const double mean = mean_level(object.texture);
  const Vec3 p0 = object.mesh.corner(f, 0);
  const Vec2 u0 = chart[0];
  const Vec2 corners[4] = {chart[0], chart[1], chart[2], (chart[0] + chart[1] + chart[2]) / 3};
  double most = -1e300, least = 1e300;
  int finest = INT_MAX;
  bool straddles = false;
  for (const Vec2& uc : corners) {
    const Vec3 pw = p0 + tangent * (uc - u0);
    if (!(-camera.to_camera(pw).z() > camera.spec().near)) {
      straddles = true;
      continue;
    }
    const FootprintScales fp = minification(camera, pw, tangent);
    const double level = sample_level(fp, options.lod_footprint, uniform, mean);
    most = std::max(most, level), least = std::min(least, level);
    // Half a level to spare; about level 0, the magnified rule's own margin (finest_texel_level).
    finest = std::min(finest, uniform || level >= 0.5 ? static_cast<int>(std::floor(level - 0.5))
                                                      : finest_texel_level(fp, options.lod_footprint));
  }
  LevelRange r;
  r.start = straddles || !std::isfinite(most)
                ? top
                : static_cast<int>(std::clamp(std::ceil(most + 0.5), double(kFinestLevel), double(top)));
  // Levels below the finest have no share on the face: not enumerated (a face wholly at coarse
  // levels, a constant material over UVs of many repeats, has no finer lattice walked). A face
  // across the near plane is magnified without bound near it: its walk may go to the finest.
  r.finest = straddles || !std::isfinite(least) ? kFinestLevel : std::clamp(finest, kFinestLevel, r.start);
  return r;
}

}  // namespace sampling

using namespace sampling;

int sample_levels(const Texture& texture) {
  const int levels = quadtree_levels(texture);
  if (own_chart(texture)) return kCoarsestLevel;
  const TextureLevel& top = texture.level(levels);
  return repeats(texture) && top.width == 1 && top.height == 1 ? kCoarsestLevel : levels;
}

int quadtree_levels(const Texture& texture) {
  int levels = 0;
  while (levels + 1 < texture.level_count() && texture.width() % (2 << levels) == 0 &&
         texture.height() % (2 << levels) == 0)
    ++levels;
  return levels;
}

}  // namespace splat
