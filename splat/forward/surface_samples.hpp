#pragma once
/// Texels to surface samples (docs/design.md section 5, steps 1-2). Each triangle is rasterized in
/// texture space with the top-left rule, so a chart's shared edges give each texel once; every
/// covered texel center becomes a sample: position and normal by barycentric interpolation, the
/// texel's color, the face's tangent frame T = dp/du. It is projected, x_k = pi(p_k), with
/// A_k = D pi(p_k) T and J_k = A_k^-1.
///
/// The level of detail (docs/forward.md): where a texel's footprint passes the filter's budget,
/// samples come from coarser pyramid levels, blended as trilinear MIP mapping blends a lookup.
/// Each point of a chart has a continuous level lambda (lod_level: by the footprint's major axis,
/// bounded by its minor one), and the two levels that bracket it share it, 1 - |lambda - L|
/// each (Splat::share). Each level's lattice of kernels sums to 1 on its own, so the shares
/// keep the sum at 1 across the levels' seams (the plane to the horizon: every interior pixel's
/// weight within 0.05 of 1). A face starts at the coarsest level with a share on it (level 0
/// for most, sampled by rows as without a pyramid) and a quadtree refines a texel while the
/// finer level has a share there, so a plane receding to the horizon needs a bounded number of
/// samples instead of one per level-0 texel. render.forward_levels "level0" turns it off.

#include <algorithm>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "splat/forward/splatter.hpp"
#include "splat/forward/texture_reconstruction.hpp"
#include "splat/scene/scene_objects.hpp"

namespace splat {

struct SampleCounts {
  uint64_t made = 0, behind = 0, back_facing = 0, degenerate = 0, outside_texture = 0, footprint_caps = 0;
  uint64_t skipped_behind = 0, skipped_off_screen = 0;  ///< texel squares never sampled (any level)
  uint64_t skipped_back_facing = 0;                     ///< the pyramid's: faces turned away, never sampled
  uint64_t skipped_no_share =
      0;  ///< blocks of squares of a level without a share there, nor finer levels' (level_bounds)
  uint64_t skipped_outside_window = 0;  ///< a window's render: faces whose splats cannot reach it
  std::vector<uint64_t> by_level;       ///< samples made at each pyramid level
  std::vector<uint64_t> below_level0;   ///< samples of the magnified levels -1, -2, ... (texel 2^L)

  void merge(const SampleCounts& o) {
    made += o.made, behind += o.behind, back_facing += o.back_facing;
    degenerate += o.degenerate, outside_texture += o.outside_texture, footprint_caps += o.footprint_caps;
    skipped_behind += o.skipped_behind, skipped_off_screen += o.skipped_off_screen;
    skipped_back_facing += o.skipped_back_facing, skipped_outside_window += o.skipped_outside_window;
    skipped_no_share += o.skipped_no_share;
    if (by_level.size() < o.by_level.size()) by_level.resize(o.by_level.size(), 0);
    for (size_t l = 0; l < o.by_level.size(); ++l) by_level[l] += o.by_level[l];
    if (below_level0.size() < o.below_level0.size()) below_level0.resize(o.below_level0.size(), 0);
    for (size_t l = 0; l < o.below_level0.size(); ++l) below_level0[l] += o.below_level0[l];
  }
  void count_level(int level) { ++(level >= 0 ? by_level[level] : below_level0[-1 - level]); }
};

struct SampleOptions {
  double max_footprint = 16;  ///< the filter's: texels per pixel before a coarser level
  /// false: level 0 only, one sample per texel (the level of detail off, and no magnified levels)
  bool pyramid = false;
  double lod_footprint = 8;         ///< texels per pixel where the next coarser level starts to share
  double kernel_reach = 8;          ///< a splat's reach in texel sizes on screen (a bound over the kernels)
  double reconstruction_reach = 3;  ///< the kernel's half extent at a unit footprint, texels
  uint64_t budget = 48'000'000;     ///< samples a render may make (sample_budget)
  /// Surfels: the kernel's unit is the spacing (interpolating kernels), else the radius.
  bool surfel_spacing = true;
  /// The magnified levels' colors (texture_reconstruction.hpp); null: the texel holding the point.
  std::shared_ptr<const TextureReconstruction> reconstruction;
  std::string where;  ///< names the scene in the budget error
  /// Not empty: a window's render (SplatOptions::window), whose samples are only those of faces
  /// whose splats may reach it (face_reaches_window, with the splatter's face_reach): the rest
  /// would add to none of its pixels.
  PixelWindow window;
  double face_reach = 0;
  /// false: a progress line on a terminal ("render: 42%, ..."), counted in waves splatted
  bool quiet = true;
  /// Per face of every object, in order (empty: none): the depth pass shows its back at a pixel
  /// (sees_back). A closed mesh's faces turned away are culled unless so seen: the camera is
  /// inside the mesh.
  std::vector<uint8_t> backs_seen;
};

struct SurfaceSamples {
  SplatList splats;
  std::vector<FaceMap> maps;         ///< one per face of every object, in order
  std::vector<SampleCounts> counts;  ///< per object
};

/// The samples a render of `pixels` pixels (a window's, or the whole image's) may make: 64 a
/// pixel, and at least 48M. The level of detail makes a few a covered pixel (docs/forward.md,
/// "Every scale"), so past that the texture or the UVs ask for more than the screen can show:
/// `level0` on a receding plane, say, one sample a texel of a 64k^2 texture.
constexpr uint64_t sample_budget(uint64_t pixels) {
  return std::max<uint64_t>(48'000'000, 64 * pixels);
}

/// The samples of every object, in a fixed order (objects, faces, quadtree) for any thread count.
SurfaceSamples make_surface_samples(const std::vector<SceneObject>& objects, const Camera& camera,
                                    const SampleOptions& options, int threads);

/// Receives the samples wave by wave, in order (the parts of a wave one after the other).
using SampleSink = std::function<void(std::span<const std::span<const Splat>> parts)>;

/// The same samples streamed: sink gets each wave (about 2^15 samples) as it is made and `out`
/// gets no splats, so the samples in flight take a bounded memory. out.maps is sized first and
/// a wave's maps are filled before sink sees it. The sink of one wave runs while the next is
/// sampled (in order, one call at a time), unless serial_stages(): it must not touch out.counts
/// or the maps of faces not yet sampled.
/// SPLAT_STAGES=serial in the environment: sampling and the sink take turns instead, so each
/// stage's seconds are its own (`splat bench render` times the splatter so).
bool serial_stages();

void stream_surface_samples(const std::vector<SceneObject>& objects, const Camera& camera,
                            const SampleOptions& options, int threads, SurfaceSamples& out,
                            const SampleSink& sink);

/// The exact map of a plane through p with texel coordinates u at its three points (Eq. 1): with
/// M = K [P0 P1 P2] (camera space) and U the points' texels, (s w, t w, w) = [U; 1] M^-1 (x, y, 1),
/// and w = 1 / depth. False if the points or their texels are degenerate.
bool face_map(const Camera& camera, const Vec3 (&p)[3], const Vec2 (&u)[3], FaceMap& map);

/// Levels 0..L usable by the quadtree: both sizes divisible by 2^L, so a level's texels tile the
/// level-0 lattice exactly (and wrap addressing repeats at every level).
int quadtree_levels(const Texture& texture);

/// The coarsest level the forward samples a texture at: quadtree_levels, or kCoarsestLevel where
/// every level past the pyramid's top has one known value: a uniform texture's (clamp or wrap),
/// or a wrapped texture's mean where the top is one texel (a texel of 2^L >= the texture's size,
/// aligned to it, spans whole periods). So the repeats of a wrapped texture do not multiply the
/// samples: a face takes the level its footprint asks for, however many repeats it spans.
int sample_levels(const Texture& texture);
constexpr int kCoarsestLevel = 24;

}  // namespace splat
