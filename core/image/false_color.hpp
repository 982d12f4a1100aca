#pragma once
/// False-color ramps for maps written as pictures (error heat-maps, weight, leakage).

#include <algorithm>
#include <array>
#include <cmath>

#include "core/image/image.hpp"

namespace splat {

/// A perceptually ordered heat ramp (black, purple, red, orange, yellow, white; close to
/// matplotlib's "inferno"), for t in [0, 1]; linear RGB values meant to be stored as they are.
inline Rgba heat_color(double t) {
  static constexpr std::array<std::array<float, 3>, 6> stops = {{{0.00f, 0.00f, 0.02f},
                                                                 {0.34f, 0.06f, 0.43f},
                                                                 {0.73f, 0.21f, 0.33f},
                                                                 {0.97f, 0.50f, 0.09f},
                                                                 {0.98f, 0.85f, 0.22f},
                                                                 {0.99f, 1.00f, 0.88f}}};
  if (!(t > 0)) t = 0;
  t = std::min(t, 1.0) * (stops.size() - 1);
  const size_t k = std::min<size_t>(static_cast<size_t>(t), stops.size() - 2);
  const float f = static_cast<float>(t - k);
  Rgba c{0, 0, 0, 1};
  for (int ch = 0; ch < 3; ++ch) c[ch] = stops[k][ch] + f * (stops[k + 1][ch] - stops[k][ch]);
  return c;
}

}  // namespace splat
