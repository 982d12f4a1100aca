#pragma once
/// SSIM as Wang, Bovik, Sheikh and Simoncelli define it (IEEE TIP 13(4), 2004, Eq. 13):
///   SSIM(x, y) = (2 mu_x mu_y + C1)(2 sigma_xy + C2) / ((mu_x^2 + mu_y^2 + C1)(sigma_x^2 + sigma_y^2 + C2))
/// with local statistics under an 11 x 11 circular-symmetric Gaussian window (sigma 1.5, weights
/// normalized to sum 1), C1 = (K1 L)^2, C2 = (K2 L)^2, K1 = 0.01, K2 = 0.03, L the data range
/// (1 here). The map is evaluated only at window positions that lie wholly inside the image
/// ("valid"), so it is (w - 10) x (h - 10); the SSIM of an image is the mean of that map. Input is
/// one plane (luminance); statistics are weighted moments (sigma^2 = E[x^2] - mu^2), as in Wang's
/// own ssim_index.m.

#include <cstddef>
#include <vector>

namespace splat {

struct SsimMap {
  static constexpr int kRadius = 5;  ///< window 2 * 5 + 1 = 11
  int width = 0, height = 0;         ///< of the map: image size less 2 * kRadius
  std::vector<double> values;        ///< row-major; map (i, j) is the window centered on pixel (i + 5, j + 5)

  double at(int i, int j) const { return values[static_cast<size_t>(j) * width + i]; }
  /// Mean over the map (NaN when the image is smaller than the window).
  double mean() const;
};

/// x and y: w * h values each, row-major.
SsimMap ssim_map(const std::vector<float>& x, const std::vector<float>& y, int w, int h,
                 double data_range = 1.0);

}  // namespace splat
