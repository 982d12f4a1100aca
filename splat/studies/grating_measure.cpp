#include "splat/studies/grating_measure.hpp"

#include <cmath>

#include <fmt/format.h>

#include "core/filters/filter_registry.hpp"
#include "core/filters/homography_map.hpp"
#include "core/geometry/homography.hpp"
#include "core/measure/grating.hpp"
#include "core/texture/procedural.hpp"
#include "core/texture/texture.hpp"
#include "splat/backward/backward.hpp"
#include "splat/forward/forward_warp.hpp"

namespace splat {

Mat2 anisotropic_map(double major, double minor, double angle_deg) {
  const double a = angle_deg * M_PI / 180;
  Mat2 r;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return r * Vec2(major, minor).asDiagonal() * r.transpose();
}

GratingMeasure measure_grating(const std::string& spec, const Mat2& m, const Vec2& f_out, bool forward,
                               int threads, Image* window) {
  constexpr int kOut = kGratingOutput, kMargin = kGratingMargin;
  constexpr double kAmplitude = kGratingAmplitude;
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
  Texture texture(
      make_procedural(
          fmt::format("grating:size=[{},{}],frequency={:.17g},angle={:.17g},amplitude={},"
                      "mean=0.5",
                      size, size, f_in.norm(), std::atan2(f_in.y(), f_in.x()) * 180 / M_PI, kAmplitude),
          "grating"),
      Addressing(Address::clamp));
  Mat3 h = Mat3::Identity();
  h.topLeftCorner<2, 2>() = m;
  h.topRightCorner<2, 1>() = b;
  const Homography map(h);
  auto filter = make_filter(spec, "grating");
  filter->prepare(texture);
  Image out;
  if (forward) {
    SplatOptions so;
    so.threads = threads;
    out = std::move(forward_warp(texture, map, *filter, kOut, kOut, so).splats.color);
  } else {
    out = render_backward(texture, HomographyMap(map), *filter, kOut, kOut, threads).image;
  }
  if (window) {
    *window = Image(kOut - 2 * kMargin, kOut - 2 * kMargin);
    for (int y = 0; y < window->height(); ++y)
      for (int x = 0; x < window->width(); ++x) {
        const float r = out.at(x + kMargin, y + kMargin).r;
        window->at(x, y) = {r, r, r, 1};
      }
  }
  const GratingFit fit = fit_grating(out, f_out, Tile{kMargin, kMargin, kOut - kMargin, kOut - kMargin});
  return {passband_gain(fit, kAmplitude), aliasing_residual(fit, kAmplitude)};
}

}  // namespace splat
