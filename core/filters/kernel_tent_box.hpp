#pragma once
/// The aliasing baselines: kernels of fixed size in texel units, no prefilter whatever J says.
/// `tent`: bilinear reconstruction, tent(ds) tent(dt). `box`: nearest texel, box(ds) box(dt).
/// Both separable and of integral 1.

#include "core/filters/filter_entry.hpp"
#include "core/filters/kernel1d.hpp"
#include "core/geometry/linalg.hpp"

namespace splat {

struct TentKernel {
  static constexpr const char* name = "tent";
  struct Footprint {};
  static constexpr bool separable = true;
  Footprint footprint(const Mat2&) const { return {}; }
  double extent(const Footprint&) const { return 1; }
  Vec2 half_extent(const Footprint&) const { return {1, 1}; }
  float weight_s(const Footprint&, float ds) const { return tent(ds); }
  float weight_t(const Footprint&, float dt) const { return tent(dt); }
  float weight(const Footprint& f, float ds, float dt) const { return weight_s(f, ds) * weight_t(f, dt); }
};

struct BoxKernel {
  static constexpr const char* name = "box";
  struct Footprint {};
  static constexpr bool separable = true;
  Footprint footprint(const Mat2&) const { return {}; }
  double extent(const Footprint&) const { return 1; }
  Vec2 half_extent(const Footprint&) const { return {0.5, 0.5}; }
  float weight_s(const Footprint&, float ds) const { return box(ds); }
  float weight_t(const Footprint&, float dt) const { return box(dt); }
  float weight(const Footprint& f, float ds, float dt) const { return weight_s(f, ds) * weight_t(f, dt); }
};

/// The registry's `tent` and `box`.
FilterEntry tent_entry();
FilterEntry box_entry();

}  // namespace splat
