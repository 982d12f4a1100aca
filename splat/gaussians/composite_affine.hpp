#pragma once
/// The compositor of Gaussians projected by 3DGS's affine model: its splat, o exp(-1/2 d^T Q d)
/// with Q the inverse of the filtered screen covariance (the filters `dilate`, `compensated`,
/// `mip`, `ewa` and `none`), or that splat integrated over the pixel's square in the frame of its
/// principal axes (`analytic`; docs/gaussians.md). Built for throughput: each Gaussian is binned
/// to the tiles its ellipse reaches (where o G can reach 1/255), not to its square's; a tile
/// takes its Gaussians front to back over all its pixels at once in single-precision vectors,
/// with an exp of stated error (fast_exp), and stops when every pixel's transmittance is spent.
/// Each pixel sees the same sequence of tests as render_gaussians.hpp states, so the image is
/// that definition's up to single precision. Internal to render_gaussians.cpp.

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/geometry/pixel_window.hpp"
#include "core/image/image.hpp"

namespace splat {

/// What a Gaussian's response is at a pixel.
enum class AffineResponse {
  splat,           ///< o exp(-1/2 d^T Q d)
  pixel_integral,  ///< o times the integrals of the Gaussian over the pixel along its two axes
};

/// One Gaussian as the compositor needs it, in compositing order.
struct AffineGaussian {
  double mx, my;  ///< its mean, pixels (a float's step at 2000 px would move o G by 2e-4)
  /// d^T Q d = qa dx^2 + qb dx dy + qc dy^2: a splat's Q; for a pixel integral, the ellipse that
  /// bounds where it can reach 1/255 (pixel_integral_bound), with most = 1
  float qa, qb, qc;
  float opacity;  ///< o, with the filter's compensation
  float r, g, b;  ///< its colour
  float depth;    ///< of its mean
  /// the most d^T Q d where o G can reach 1/255, 2 ln(255 o), with a margin of 1e-3 (relative and
  /// absolute) over single precision's rounding (affine_reach); negative: nowhere
  float most;
  int x0, y0, x1, y1;  ///< the pixels [x0, x1) x [y0, y1) of its square (3DGS's radius)
  /// pixel_integral: the principal axes (unit columns (e11, e21) and (e12, e22)) and the
  /// standard deviations along them, pixels
  float e11 = 1, e12 = 0, e21 = 0, e22 = 1, s1 = 0, s2 = 0;
};

/// For a pixel integral: the ellipse holding every pixel centre where it may reach 1/255. Along
/// an axis the integral over [u - 1/2, u + 1/2] is at most exp(-(|u| - 1/2)^2 / 2 s^2), so
/// o G >= 1/255 needs sum (|u_i| - 1/2)^2 / s_i^2 <= 2 ln(255 o) = m: inside the ellipse of
/// semi-axes s_i sqrt(m) grown by the half-diagonal sqrt(2) / 2 of the pixel's square. Sets
/// qa, qb, qc and most (1, or -1 where o < 1/255) from the axes, the deviations and the opacity.
void pixel_integral_bound(AffineGaussian& g);

/// AffineGaussian::most for opacity o.
inline float affine_reach(double opacity) {
  return static_cast<float>(2 * std::log(255.0 * opacity) * (1 + 1e-3) + 1e-3);
}

// 8-lane vectors pass only within the AVX2 builds, which inline these.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

/// W lanes of T as one vector value V, and back (GCC's vector extension; no alignment asked).
template <class V, class T>
[[gnu::always_inline]] inline V load_lanes(const T* p) {
  V v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
template <class V, class T>
[[gnu::always_inline]] inline void store_lanes(T* p, V v) {
  __builtin_memcpy(p, &v, sizeof v);
}

/// The bits that make 2^n for exp_by_polynomial: 1.5 2^m (m the mantissa's bits), its bits, the
/// exponent's bias and place.
template <class S>
struct ExpBits;
template <>
struct ExpBits<float> {
  static constexpr float round = 12582912.0f;
  static constexpr int32_t round_bits = 0x4B400000, bias = 127, shift = 23;
};
template <>
struct ExpBits<double> {
  static constexpr double round = 6755399441055744.0;
  static constexpr int64_t round_bits = 0x4338000000000000, bias = 1023, shift = 52;
};

/// exp on S (float or double), F a vector of S or S itself, I the integer (vector) of its size.
template <class S, class F, class I>
[[gnu::always_inline]] inline F exp_by_polynomial(F x) {
  const S kLog2e = S(1.4426950408889634), kLn2Hi = S(0.693359375), kLn2Lo = S(-2.1219444005469058e-4);
  const F clamped = x < S(-87) ? F{} - S(87) : x;
  // n = round(x log2 e) by the adder's own rounding: 1.5 2^m pushes the fraction out and leaves
  // n in the sum's low bits (no floor, which SSE2 has no instruction for).
  const F shifted = clamped * kLog2e + ExpBits<S>::round;
  const F n = shifted - ExpBits<S>::round;
  const F f = (clamped - n * kLn2Hi) - n * kLn2Lo;
  // Taylor's coefficients to f^6 / 720: the remainder f^7 / 5040 < 2e-8 on |f| <= ln 2 / 2
  F p = F{} + S(1) / 720;
  p = p * f + S(1) / 120;
  p = p * f + S(1) / 24;
  p = p * f + S(1) / 6;
  p = p * f + S(0.5);
  p = p * f + S(1);
  p = p * f + S(1);
  I k;
  __builtin_memcpy(&k, &shifted, sizeof k);
  const I bits = (k - ExpBits<S>::round_bits + ExpBits<S>::bias) << ExpBits<S>::shift;  // 2^n's exponent
  F scale;
  __builtin_memcpy(&scale, &bits, sizeof scale);
  return x < S(-87) ? F{} : p * scale;
}

#pragma GCC diagnostic pop

/// exp(x) for x in [-87, 0] to relative 3e-7 (2.5e-7 measured, test), from 2^n times a polynomial of
/// degree 6 on [-ln 2 / 2, ln 2 / 2]; 0 below. Plain float operations, so the compiler
/// vectorizes its loops and every machine gets the same values.
inline float fast_exp(float x) {
  return exp_by_polynomial<float, float, int32_t>(x);
}

struct AffineComposite {
  Image color;               ///< colour + T background, alpha 1 - T (display values)
  std::vector<float> depth;  ///< the depth of the first Gaussian that contributed, else +inf
  uint64_t pairs = 0;        ///< Gaussian-pixel pairs evaluated
  uint64_t tile_lists = 0;   ///< Gaussians binned to tiles, summed over the tiles
};

/// The image of `gaussians` over the pixels of `window` (the whole w x h image if empty) on
/// `background`, an image of the window's size, tile-parallel on `threads`: the same bytes for any thread
/// count. Unless `quiet`, a progress line on a terminal (core/base/progress.hpp), a tick a tile.
AffineComposite composite_affine(const std::vector<AffineGaussian>& gaussians, AffineResponse response,
                                 int width, int height, const PixelWindow& window, const float background[3],
                                 int threads, bool quiet = true);

/// The pair loop's bound: Gaussian-pixel pairs a second of a tile's loop alone, on `threads`
/// threads, over Gaussians that each cover a whole tile and never spend its transmittance (no
/// binning, no culling, no early end): the bench's bare loop.
double bare_pair_rate(int threads);

}  // namespace splat
