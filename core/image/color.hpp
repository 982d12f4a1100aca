#pragma once
/// sRGB transfer functions (IEC 61966-2-1). Colors inside splat are linear floats; 8-bit
/// textures are decoded on load and PNG output is encoded on save (docs/design.md section 6).

#include <cmath>

namespace splat {

inline float srgb_to_linear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

inline float linear_to_srgb(float c) {
  if (!(c > 0.0f)) return 0.0f;  // also maps NaN to 0
  return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

/// Exact 8-bit decoding: the 256 linear values of the sRGB codes.
const float* srgb8_to_linear_table();

/// Exact 8-bit encoding: the code whose decoded value is nearest in sRGB space, i.e.
/// round(255 linear_to_srgb(c)), found by binary search in the 255 midpoint thresholds.
unsigned char linear_to_srgb8(float c);

/// Plain 8-bit quantization of a value in [0, 1] (for data stored without a transfer function).
inline unsigned char quantize8(float c) {
  if (!(c > 0.0f)) return 0;
  if (c >= 1.0f) return 255;
  return static_cast<unsigned char>(c * 255.0f + 0.5f);
}

}  // namespace splat
