#pragma once
/// The forward's level of detail rule (docs/forward.md, docs/points.md), shared by the texels'
/// pyramid (surface_samples.cpp) and the surfels' tree (surfel_samples.cpp): which level a
/// footprint wants, and the footprint budget of the samples that share a coarser level.

#include <algorithm>
#include <cmath>

#include "core/footprint.hpp"
#include "core/linalg.hpp"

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
inline double lod_level(const PrincipalFootprint& f, double lod_footprint) {
  return std::min(std::log2(f.s1 / lod_footprint), std::log2(std::sqrt(2.0) * f.s2));
}

/// The footprint J = A^-1 of A = D pi T (pixels per texel); s1 and s2 huge where A is singular
/// (the samplers cull such a sample as degenerate).
inline PrincipalFootprint footprint_of(const Mat2& a) {
  if (!(std::abs(a.determinant()) > 1e-12) || !a.allFinite()) {
    PrincipalFootprint huge;
    huge.s1 = huge.s2 = 1e30;
    return huge;
  }
  return principal_footprint(a.inverse());
}

}  // namespace splat
