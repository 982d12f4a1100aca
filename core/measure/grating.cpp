#include "core/measure/grating.hpp"

#include <cmath>

#include <Eigen/Cholesky>

namespace splat {

GratingFit fit_grating(const Image& image, const Vec2& f, const Tile& window) {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  double sum = 0, sum2 = 0;
  long n = 0;
  for (int y = window.y0; y < window.y1; ++y)
    for (int x = window.x0; x < window.x1; ++x) {
      const double v = image.at(x, y).r;
      const double phase = 2 * M_PI * (f.x() * (x + 0.5) + f.y() * (y + 0.5));
      const Eigen::Vector3d row(1, std::cos(phase), std::sin(phase));
      ata += row * row.transpose();
      atb += row * v;
      sum += v, sum2 += v * v;
      ++n;
    }
  GratingFit fit;
  if (n == 0) return fit;
  const Eigen::Vector3d c = ata.ldlt().solve(atb);
  fit.mean = c(0);
  fit.amplitude = std::hypot(c(1), c(2));
  const double mean = sum / n;
  fit.rms = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
  return fit;
}

}  // namespace splat
