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

/// exp(x) for x in [-87, 0] to relative 3e-7 (2.5e-7 measured, test), from 2^n times a polynomial of
/// degree 6 on [-ln 2 / 2, ln 2 / 2]; 0 below. Plain float operations, so the compiler
/// vectorizes its loops and every machine gets the same values.
/// F is float or a vector of floats, I the int (vector) of its size.
template <class F, class I>
[[gnu::always_inline]] inline F exp_by_polynomial(F x) {
  const float kLog2e = 1.44269504f, kLn2Hi = 0.693359375f, kLn2Lo = -2.12194440e-4f;
  const F clamped = x < -87.0f ? F{} - 87.0f : x;
  // n = round(x log2 e) by the float adder's own rounding: 1.5 2^23 pushes the fraction out and
  // leaves n in the sum's low bits (no floor, which SSE2 has no instruction for).
  const float kRound = 12582912.0f;
  const F shifted = clamped * kLog2e + kRound;
  const F n = shifted - kRound;
  const F f = (clamped - n * kLn2Hi) - n * kLn2Lo;
  // Taylor's coefficients to f^6 / 720: the remainder f^7 / 5040 < 2e-8 on |f| <= ln 2 / 2
  F p = F{} + 1.0f / 720;
  p = p * f + 1.0f / 120;
  p = p * f + 1.0f / 24;
  p = p * f + 1.0f / 6;
  p = p * f + 0.5f;
  p = p * f + 1.0f;
  p = p * f + 1.0f;
  I k;
  __builtin_memcpy(&k, &shifted, sizeof k);
  const I bits = (k - 0x4B400000 + 127) << 23;  // 0x4B400000: the bits of 1.5 2^23; 2^n's exponent
  F scale;
  __builtin_memcpy(&scale, &bits, sizeof scale);
  return x < -87.0f ? F{} : p * scale;
}

inline float fast_exp(float x) {
  return exp_by_polynomial<float, int>(x);
}

struct AffineComposite {
  Image color;               ///< colour + T background, alpha 1 - T (display values)
  std::vector<float> depth;  ///< the depth of the first Gaussian that contributed, else +inf
  uint64_t pairs = 0;        ///< Gaussian-pixel pairs evaluated
  uint64_t tile_lists = 0;   ///< Gaussians binned to tiles, summed over the tiles
};

/// The image of `gaussians` over the pixels of `window` (the whole w x h image if empty) on
/// `background`, tile-parallel on `threads`: the same bytes for any thread count. Unless
/// `quiet`, a progress line on a terminal (core/base/progress.hpp), a tick a tile.
AffineComposite composite_affine(const std::vector<AffineGaussian>& gaussians, AffineResponse response,
                                 int width, int height, const PixelWindow& window, const float background[3],
                                 int threads, bool quiet = true);

/// The pair loop's bound: Gaussian-pixel pairs a second of a tile's loop alone, on `threads`
/// threads, over Gaussians that each cover a whole tile and never spend its transmittance (no
/// binning, no culling, no early end): the bench's bare loop.
double bare_pair_rate(int threads);

}  // namespace splat
