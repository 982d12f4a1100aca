#pragma once
/// The forward's level of detail rule (docs/forward.md, docs/points.md), shared by the texels'
/// pyramid (surface_samples.cpp) and the surfels' tree (surfel_samples.cpp): which level a
/// footprint wants, and the footprint budget of the samples that share a coarser level.

#include <algorithm>
#include <cmath>

#include "core/geometry/footprint.hpp"
#include "core/geometry/linalg.hpp"

namespace splat {

/// The forward's footprint budget on the pyramid, in multiples of the filter's max_footprint, for
/// samples that take a share of a coarser level: lod_level() keeps their major axis within it up
/// to an anisotropy s1 / s2 of 90. A sample wholly at level 0 keeps the filter's budget, as
/// without the pyramid: unclamped, the grazing texels at a silhouette (s1 >> s2 <= 1) would
/// spread their kernels past it.
constexpr double kLodBudget = 8;

/// The level of detail at a point whose level-0 footprint J has singular values s1 >= s2 (texels
/// per pixel): the continuous level lambda, whose two bracketing levels floor(lambda) and
/// floor(lambda) + 1 are both used (Splat::share). By the major axis, lambda = log2(s1 / m) with m
/// the lod_footprint (by default max_footprint / 2): those levels' footprints are m to 2m (at most
/// max_footprint by default) and m / 2 to m texels per pixel, and none is clamped. But a grazing
/// or degenerate footprint (s1 >> s2, e.g. at a sphere's pole) would then take a level whose
/// texels are magnified across: its splats streak past the silhouette, and the level blurs the
/// texture across (as trilinear MIP mapping, and backward's level choice, blur it). So lambda is
/// at most log2(sqrt(2) s2), where a texel of the finer level spans at most 1.4 pixels across and
/// one of the coarser 2.8; the major axis then takes up to sqrt(2) s1 / s2 texels per pixel. A
/// looser bound blurs across as backward's level choice does, a tighter one leaves gaps where
/// the major axis passes the budget (docs/forward.md has the measurements). Not bounded to the
/// pyramid's levels. Inline: the samplers call it per sample.
inline double lod_level(const FootprintScales& f, double lod_footprint) {
  return std::log2(std::min(f.s1 / lod_footprint, std::sqrt(2.0) * f.s2));  // log2 is increasing
}

/// Magnification (docs/forward.md, "Every scale"): where a texel's image is longer than 2 pixels
/// across, a face is sampled on a finer lattice than its texels, level L < 0 of texel size
/// 2^L, so that a sample's kernel, about a lattice cell wide, spans about a pixel. At level
/// lambda the lattice cell's longest image is 2^lambda / s2 pixels; the rule aims it at
/// kMagnifiedSpacing, so the two levels that share a point have cells of 1/3 to 4/3 px and a
/// reconstruction kernel of radius 3 cells reaches at most 4 px past the last sample (the
/// leakage at a silhouette stays the few pixels the paper studies).
constexpr double kMagnifiedSpacing = 2.0 / 3;
/// The finest level a face is sampled at: a texel magnified 4096 times.
constexpr int kFinestLevel = -12;

/// The level of a lattice whose cells' longest image is kMagnifiedSpacing pixels, but no finer
/// than one whose cells take lod_footprint along the major axis: where a texel is magnified
/// one way and minified the other (a sliver of a UV chart, a grazing close-up), the cells at
/// lambda stay at most lod_footprint / kMagnifiedSpacing a pixel (an isotropic footprint:
/// kMagnifiedSpacing^-2) instead of growing with the anisotropy s1 / s2.
inline double screen_spacing_level(const FootprintScales& f, double lod_footprint) {
  return std::log2(std::max(kMagnifiedSpacing * f.s2, f.s1 / lod_footprint));
}

/// The level of detail of a texel sample at every scale: lod_level where the texture is
/// minified (lambda >= 0, the levels of the pyramid), else the magnified levels' rule, whose
/// levels lie below 0 once a texel's image passes 2 pixels across (s2 < 1/2). The two meet at 0
/// with no jump: the ramp 3 log2(2 s2) takes lambda from 0 at a texel of 2 px to the spacing
/// rule at 3.5 px, so a face that runs from minified to magnified has no seam (the shares of the
/// two bracketing levels sum to 1 throughout). A texel up to 2 px across keeps one sample: a
/// finer level's samples, their color reconstructed and then splatted, blur a magnified texture
/// by half a cell more than backward's one reconstruction (docs/forward.md, "Why 2 px"), and
/// such a texel's kernel reaches 3 of its 2 px.
inline double texel_level(const FootprintScales& f, double lod_footprint) {
  const double minified = lod_level(f, lod_footprint);
  if (minified >= 0) return minified;
  const double ramp = 3 * std::log2(2 * f.s2);
  return std::min(0.0, std::max(ramp, screen_spacing_level(f, lod_footprint)));
}

/// The finest level a texel sample at footprint f may share, with half a level to spare (for
/// how the level varies over a face): texel_level's magnified rule before it is bounded by 0,
/// so a texel of 1 px (the rule at 3) is sure to need no magnified level, one of 1.9 px (0.2)
/// may.
inline int finest_texel_level(const FootprintScales& f, double lod_footprint) {
  const double minified = lod_level(f, lod_footprint);
  if (minified >= 0) return static_cast<int>(std::max(0.0, std::floor(minified - 0.5)));
  const double magnified = std::max(3 * std::log2(2 * f.s2), screen_spacing_level(f, lod_footprint));
  return static_cast<int>(std::min(0.0, std::floor(magnified - 0.5)));
}

/// A uniform texture's level (Texture::is_uniform): it has nothing to filter, so its lattice
/// needs only the screen's density, at any scale, unbounded above: cells whose longest image is
/// a pixel (the kernel of a cell then reaches as far as a minified texel's, its radius in
/// pixels), no finer than lod_footprint along the major axis. On its faces' chart of screen
/// pixels (surface_samples.cpp, own_chart) that is level 0 about, one sample a covered pixel
/// however its UVs run (a constant material over UVs of +-1000 repeats makes as many as one
/// over [0, 1]).
inline double uniform_level(const FootprintScales& f, double lod_footprint) {
  return std::log2(std::max(f.s2, f.s1 / lod_footprint));
}

/// The Jacobian a magnified level's sample (texel 2^L < 1 level-0 texel) is splatted with, from
/// its own J (texels of its level per pixel). Its color is the texture already reconstructed
/// by the filter's kernel of one texel (TextureReconstruction), so along an axis where the
/// texture is magnified (s < 1 level-0 texel per pixel) the splat need only reconstruct its
/// own lattice: the kernel of one of its texels, not of a pixel, which would low-pass the
/// texture once more (a windowed sinc's roll-off twice). Along a minified axis (s >= 1) it keeps
/// the footprint, the prefilter.
/// Between, the width w (level-0 texels) runs from the lattice's texel at s = 1/2 to s at
/// s = 1 (w = max(2^L, 2 s - 1)), so no seam where s passes 1; never wider than s, so the
/// first-order box of the support still holds its exact image.
inline Mat2 magnified_jacobian(const Mat2& j, double texel) {
  const PrincipalFootprint f = principal_footprint(j);
  auto factor = [&](double s) {  // s in this level's texels; w / s with s0 = s texel
    const double s0 = s * texel;
    if (!(s0 > 0) || s0 >= 1) return 1.0;
    return std::min(s0, std::max(texel, 2 * s0 - 1)) / s0;
  };
  Mat2 u;
  u << f.e1, f.e2;
  return u * Vec2(factor(f.s1), factor(f.s2)).asDiagonal() * u.transpose() * j;
}

/// The scales of the footprint J = A^-1 of A = D pi T (pixels per texel); huge where A is singular
/// (the samplers cull such a sample as degenerate).
inline FootprintScales footprint_of(const Mat2& a) {
  if (!(std::abs(a.determinant()) > 1e-12) || !a.allFinite()) return {1e30, 1e30};
  return inverse_scales(a);
}

}  // namespace splat
