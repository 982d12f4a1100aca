#pragma once
/// A grating of known output frequency warped by an affine map (DESIGN section 7): the texture
/// holds cos(2 pi f_in . u) with f_in = M^-T f_out, so that under u = M x + b the output is a
/// sinusoid of frequency f_out (cycles per output pixel), whatever M does.

#include <string>

#include "linalg.hpp"

namespace splat::test {

struct GratingMeasure {
  double gain;      ///< fitted amplitude / input amplitude
  double residual;  ///< RMS about the mean / input RMS
};

/// Warps the grating through `spec` and measures it over the output's interior.
GratingMeasure measure_grating(const std::string& spec, const Mat2& m, const Vec2& f_out);

/// u = R(angle) diag(major, minor) R(angle)^T: minification `major` along screen direction
/// (cos angle, sin angle) and `minor` across it.
Mat2 anisotropic_map(double major, double minor, double angle_deg);

}  // namespace splat::test
