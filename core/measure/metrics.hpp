#pragma once
/// Image metrics against a reference (docs/design.md section 7), on values as stored in [0, 1].
/// MSE is the mean over pixels and the R, G, B channels; PSNR = 10 log10(1 / MSE).

#include "core/image/image.hpp"

namespace splat {

double mse(const Image& a, const Image& b);
/// Infinite for identical images.
double psnr_from_mse(double mse);
inline double psnr(const Image& a, const Image& b) {
  return psnr_from_mse(mse(a, b));
}

}  // namespace splat
