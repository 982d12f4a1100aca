#pragma once
/// A grating of known output frequency warped by an affine map (docs/design.md section 7): the texture
/// holds cos(2 pi f_in . u) with f_in = M^-T f_out, so that under u = M x + b the output is a
/// sinusoid of frequency f_out (cycles per output pixel), whatever M does. Measured through the
/// renderer itself (backward: `render_backward`; forward: `forward_warp`), the same code paths as
/// `splat warp`, over the output's interior.

#include <string>

#include "core/geometry/linalg.hpp"
#include "core/image/image.hpp"

namespace splat {

struct GratingMeasure {
  double gain;      ///< fitted amplitude / input amplitude (ideal 1 below 1/2 cycle per pixel)
  double residual;  ///< RMS about the mean / input RMS (ideal 0 above 1/2)
};

/// `spec` is a filter SPEC; `forward` splats it instead (a splattable kernel). Single-threaded
/// when threads = 1; the measure is the same for any count.
/// `window`, if given, receives the measured window of the output (R channel in every channel).
GratingMeasure measure_grating(const std::string& spec, const Mat2& m, const Vec2& f_out,
                               bool forward = false, int threads = 0, Image* window = nullptr);

/// Output size and the margin left out of the measurement window on each side.
constexpr int kGratingOutput = 128, kGratingMargin = 10;
/// The grating's amplitude about its mean 0.5.
constexpr double kGratingAmplitude = 0.5;

/// u = R(angle) diag(major, minor) R(angle)^T: minification `major` along screen direction
/// (cos angle, sin angle) and `minor` across it.
Mat2 anisotropic_map(double major, double minor, double angle_deg);

}  // namespace splat
