#pragma once
/// Reference-free frequency measurements (docs/design.md section 7). Under an affine map the output of a
/// grating is a sinusoid of known frequency f (cycles per output pixel, a 2D vector):
///   f < 1/2: passband gain = fitted amplitude / input amplitude (ideal 1, sharpness);
///   f > 1/2: aliasing residual = RMS about the mean / input RMS about its mean (ideal 0).
/// The fit is linear least squares of mean + a cos(2 pi f.x) + b sin(2 pi f.x) over the pixel
/// centers of a window, on one channel (R).

#include "core/filters/filter.hpp"
#include "core/geometry/linalg.hpp"
#include "core/image/image.hpp"

namespace splat {

struct GratingFit {
  double mean = 0;
  double amplitude = 0;  ///< sqrt(a^2 + b^2)
  double rms = 0;        ///< RMS about the mean of the raw values
};

GratingFit fit_grating(const Image& image, const Vec2& frequency, const Tile& window);

/// For a grating of amplitude A: gain = amplitude / A; residual = rms / (A / sqrt 2).
inline double passband_gain(const GratingFit& fit, double input_amplitude) {
  return fit.amplitude / input_amplitude;
}
inline double aliasing_residual(const GratingFit& fit, double input_amplitude) {
  return fit.rms / (input_amplitude / std::sqrt(2.0));
}

}  // namespace splat
