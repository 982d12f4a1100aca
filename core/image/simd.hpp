#pragma once
/// Four-float vectors for RGBA accumulation: one SSE register per texel on x86-64 (SSE2 is in
/// the baseline, so no -march is needed), plain floats elsewhere.

#include "core/image/image.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace splat {

#if defined(__SSE2__)
struct V4 {
  __m128 v;
  static V4 zero() { return {_mm_setzero_ps()}; }
  static V4 load(const Rgba& c) { return {_mm_load_ps(&c.r)}; }
  static V4 splat(float w) { return {_mm_set1_ps(w)}; }
  friend V4 operator+(V4 a, V4 b) { return {_mm_add_ps(a.v, b.v)}; }
  friend V4 operator*(V4 a, V4 b) { return {_mm_mul_ps(a.v, b.v)}; }
  Rgba store() const {
    Rgba c;
    _mm_store_ps(&c.r, v);
    return c;
  }
};
#else
struct V4 {
  float v[4];
  static V4 zero() { return {{0, 0, 0, 0}}; }
  static V4 load(const Rgba& c) { return {{c.r, c.g, c.b, c.a}}; }
  static V4 splat(float w) { return {{w, w, w, w}}; }
  friend V4 operator+(V4 a, V4 b) {
    return {{a.v[0] + b.v[0], a.v[1] + b.v[1], a.v[2] + b.v[2], a.v[3] + b.v[3]}};
  }
  friend V4 operator*(V4 a, V4 b) {
    return {{a.v[0] * b.v[0], a.v[1] * b.v[1], a.v[2] * b.v[2], a.v[3] * b.v[3]}};
  }
  Rgba store() const { return {v[0], v[1], v[2], v[3]}; }
};
#endif

/// sum_i w[i] c[i] over a contiguous row of texels, with two accumulators to hide add latency.
/// The summation order is fixed, so results do not depend on threads or alignment.
/// The weights come broadcast (w[i] in all four lanes), as a gather's rows share them.
inline V4 weighted_row_sum(const V4* w, const Rgba* c, int n) {
  V4 a0 = V4::zero(), a1 = V4::zero();
  int i = 0;
  for (; i + 1 < n; i += 2) {
    a0 = a0 + w[i] * V4::load(c[i]);
    a1 = a1 + w[i + 1] * V4::load(c[i + 1]);
  }
  if (i < n) a0 = a0 + w[i] * V4::load(c[i]);
  return a0 + a1;
}

}  // namespace splat
