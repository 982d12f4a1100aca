#pragma once
/// Which levels of detail a face is sampled at (docs/forward.md, "Level of detail" and "Every
/// scale"): the level-0 footprint at a point, the continuous level there, and the range of
/// levels a face's walk runs over. Internal to the surface sampling.

#include <cstddef>

#include "core/geometry/footprint.hpp"
#include "mesh/camera/camera.hpp"
#include "splat/forward/level_of_detail.hpp"
#include "splat/forward/surface_samples.hpp"

namespace splat::sampling {

// The level-0 footprint at world point pw of a face with tangent frame T.
inline FootprintScales minification(const Camera& camera, const Vec3& pw,
                                    const Eigen::Matrix<double, 3, 2>& tangent) {
  return footprint_of(camera.projection_jacobian(pw) * tangent);
}

// The level from which every texel of a texture's levels has one value, its mean, under wrap or
// mirror: the finest level of the quadtree whose texels are all equal (a one-texel top always
// is; a checker of 8-texel squares is from level 4, each texel there the mean of 2 x 2 squares),
// else none (a huge number). A level of equal 2^L-texel box means holds only frequencies that
// are multiples of 2^-L per texel, which a footprint of lod_footprint such texels (level L and
// up) filters away, so past it the texture is as good as uniform (sample_level).
double mean_level(const Texture& texture);

// The continuous level at a point of a face whose texture is `uniform` or not. Past the mean's
// level a texture is as good as uniform, and takes the uniform rule, reached by a steep ramp so
// the level has no jump: a wrapped texture minified past one repeat a pixel makes a few samples
// a pixel, not the pyramid's dozens. Inline: the samplers call it per sample.
inline double sample_level(const FootprintScales& f, double lod_footprint, bool uniform, double mean) {
  if (uniform) return uniform_level(f, lod_footprint);
  const double level = texel_level(f, lod_footprint);
  if (!(level > mean)) return level;
  return std::max(mean, std::min(uniform_level(f, lod_footprint), mean + 4 * (level - mean)));
}

// The levels face f's walk runs over: from the coarsest with a share anywhere on the face down
// to the finest, from the level at its corners and centroid with half a level to spare (the
// minification of a plane's perspective map grows with depth, so it peaks at a corner; the
// margin covers the rest). A face reaching behind the near plane starts at the top and goes
// as fine as its corners in front ask. {0, 0}: every point of the face is at level 0, sampled
// by rows as without a pyramid.
struct LevelRange {
  int start = 0, finest = 0;
};
LevelRange face_levels(const Camera& camera, const SceneObject& object, size_t f,
                       const SampleOptions& options, int top);

}  // namespace splat::sampling
