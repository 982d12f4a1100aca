#include "grating_case.hpp"

#include <fmt/format.h>

#include "grating.hpp"
#include "helpers.hpp"
#include "procedural.hpp"

namespace splat::test {

Mat2 anisotropic_map(double major, double minor, double angle_deg) {
  const double a = angle_deg * M_PI / 180;
  Mat2 r;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return r * Vec2(major, minor).asDiagonal() * r.transpose();
}

GratingMeasure measure_grating(const std::string& spec, const Mat2& m, const Vec2& f_out) {
  constexpr int kOut = 128, kMargin = 10;
  constexpr double kAmplitude = 0.5;
  const Vec2 f_in = m.inverse().transpose() * f_out;
  // Texture large enough for the output box's image plus every kernel's support.
  Vec2 lo(1e30, 1e30), hi(-1e30, -1e30);
  for (Vec2 corner : {Vec2(0, 0), Vec2(kOut, 0), Vec2(0, kOut), Vec2(kOut, kOut)}) {
    const Vec2 u = m * corner;
    lo = lo.cwiseMin(u), hi = hi.cwiseMax(u);
  }
  const double pad = 3 * m.cwiseAbs().rowwise().sum().maxCoeff() + 16;
  const int size = static_cast<int>(std::ceil((hi - lo).maxCoeff() + 2 * pad));
  const Vec2 b = Vec2(pad, pad) - lo;
  const Image texture = make_procedural(
      fmt::format("grating:size=[{},{}],frequency={:.17g},angle={:.17g},amplitude={},mean=0.5", size, size,
                  f_in.norm(), std::atan2(f_in.y(), f_in.x()) * 180 / M_PI, kAmplitude),
      "test");
  const Image out = warp(texture, affine(m, b), spec, kOut, kOut, Address::clamp);
  const GratingFit fit = fit_grating(out, f_out, Tile{kMargin, kMargin, kOut - kMargin, kOut - kMargin});
  return {passband_gain(fit, kAmplitude), aliasing_residual(fit, kAmplitude)};
}

}  // namespace splat::test
