#include "core/image/color.hpp"

#include <algorithm>
#include <array>

namespace splat {

const float* srgb8_to_linear_table() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[i] = srgb_to_linear(i / 255.0f);
    return t;
  }();
  return table.data();
}

namespace {

// thresholds[k]: the linear value where the encoded code changes from k to k + 1.
const std::array<float, 255>& thresholds() {
  static const std::array<float, 255> table = [] {
    std::array<float, 255> t{};
    for (int k = 0; k < 255; ++k) {
      // Bisect linear_to_srgb(x) * 255 = k + 1/2 in double precision.
      double lo = 0, hi = 1;
      for (int it = 0; it < 60; ++it) {
        double mid = 0.5 * (lo + hi);
        (linear_to_srgb(static_cast<float>(mid)) * 255.0 < k + 0.5 ? lo : hi) = mid;
      }
      t[k] = static_cast<float>(hi);
    }
    return t;
  }();
  return table;
}

// A first guess for each of 8192 equal steps of [0, 1]: the code at the step's start. Codes
// are closer than a step only near 0, so the guess is corrected by walking the thresholds up.
constexpr int kSteps = 8192;
const std::array<unsigned char, kSteps + 1>& first_guess() {
  static const std::array<unsigned char, kSteps + 1> table = [] {
    std::array<unsigned char, kSteps + 1> t{};
    const auto& thr = thresholds();
    for (int i = 0; i <= kSteps; ++i) {
      const float c = static_cast<float>(i) / kSteps;
      t[i] = static_cast<unsigned char>(std::upper_bound(thr.begin(), thr.end(), c) - thr.begin());
    }
    return t;
  }();
  return table;
}

}  // namespace

unsigned char linear_to_srgb8(float c) {
  if (!(c > 0.0f)) return 0;
  if (c >= 1.0f) return 255;
  static const auto& thr = thresholds();
  static const auto& guess = first_guess();
  int k = guess[static_cast<int>(c * kSteps)];
  while (k < 255 && c >= thr[k]) ++k;
  return static_cast<unsigned char>(k);
}

}  // namespace splat
