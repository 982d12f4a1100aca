#pragma once
/// What a texture-space kernel rho(du; J) provides (docs/filters.md): a kernel is a small value
/// type, and every renderer is a template over it (STYLE.md 5), so the per-texel work inlines.
///
/// Units: du = u - u_k is in texels of the level being read or splatted; J = du/dx in texels per
/// pixel. rho integrates to 1 over texture space for every J, so a lattice of splats sums to
/// about 1 at every pixel of a surface's interior (the forward mapping's normalization).

#include <concepts>
#include <string_view>

#include "core/geometry/linalg.hpp"

namespace splat {

/// A support turned to the footprint: rho is 0 outside |e1.du| <= r1, |e2.du| <= r2 (e1, e2
/// orthonormal). For a thin footprint at an angle it is far smaller than its bounding box.
struct TurnedSupport {
  Vec2 e1, e2;
  double r1, r2;
};

template <class K>
concept TextureKernel = requires(const K& k, const Mat2& jacobian, const typename K::Footprint& f, float d) {
  /// The registry's name of the filter made of this kernel ("jsinc").
  { K::name } -> std::convertible_to<std::string_view>;
  /// rho(ds, dt) = rho_s(ds) rho_t(dt) (weight_s, weight_t): a gather sums rows, then columns.
  { K::separable } -> std::convertible_to<bool>;
  /// What a pixel's J fixes about the kernel, computed once per lookup or splat.
  { k.footprint(jacobian) } -> std::same_as<typename K::Footprint>;
  /// Texels per pixel along the widest axis: past max_footprint, a coarser pyramid level is used.
  { k.extent(f) } -> std::convertible_to<double>;
  /// Half the support's texture-space bounding box: rho is 0 outside |ds| < x, |dt| < y.
  { k.half_extent(f) } -> std::convertible_to<Vec2>;
  /// rho at the texture offset (ds, dt).
  { k.weight(f, d, d) } -> std::convertible_to<float>;
}
&&(!K::separable || requires(const K& k, const typename K::Footprint& f, float d) {
  { k.weight_s(f, d) } -> std::convertible_to<float>;
  { k.weight_t(f, d) } -> std::convertible_to<float>;
});

/// Optional members a kernel may add, detected where they are used:
///   row_weights_s / row_weights_t (f, d0, w, n): a gather's row of weights, batched (gather.hpp);
///   batch_weights (f, ds, dt, w, n): rho at n offsets into w, n rounded up to a whole number of
///     8-lane steps, for the splatter (splat_weights.hpp);
///   row_span (f, dt, lo, hi): the offsets ds of texture row dt where a non-separable rho may be
///     non-zero, so a gather skips the rest of its box (jinc's ellipse; gather.hpp);
///   turned_support (f) -> TurnedSupport: the support as a turned rectangle, which the splatter
///     maps to the screen instead of the bounding box (jsinc-aniso, jinc, radial tables: the box
///     of a thin diagonal footprint is many times its area, and through the exact face map its
///     corners can reach far past the surface);
///   static constexpr bool clip_to_footprint: the axis-aligned support of a rotated anisotropic
///     footprint reaches far along the magnified direction, so the splatter may cut it across the
///     footprint's major axis (render.splat_support: footprint).

}  // namespace splat
