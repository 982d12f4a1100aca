#include "core/measure/metrics.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace splat {

double mse(const Image& a, const Image& b) {
  if (a.width() != b.width() || a.height() != b.height())
    throw std::invalid_argument("mse: images differ in size: " + a.to_string() + " vs " + b.to_string());
  double sum = 0;
  for (size_t i = 0; i < a.pixel_count(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double d = static_cast<double>(a.data()[i][c]) - b.data()[i][c];
      sum += d * d;
    }
  return sum / (3.0 * static_cast<double>(a.pixel_count()));
}

double psnr_from_mse(double m) {
  if (m <= 0) return std::numeric_limits<double>::infinity();
  return 10.0 * std::log10(1.0 / m);
}

}  // namespace splat
