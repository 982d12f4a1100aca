#pragma once
/// Scoring an image against a reference (docs/design.md section 7): MSE and PSNR over the R, G, B values
/// (PSNR = 10 log10(1 / MSE): values in [0, 1]), SSIM (ssim.hpp) on luminance, each over the whole
/// image, the interior (farther than `band` px from a boundary pixel) and the boundary band
/// (within `band` px), and the error binned by distance to the nearest boundary pixel. SSIM of a
/// region is the mean of the SSIM map over the windows centered on its pixels.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/image/image.hpp"

namespace splat {

/// Luminance weights: Rec. 709 (sRGB primaries; scikit-image's rgb2gray) or Rec. 601 (MATLAB's
/// rgb2gray, used by Wang's ssim_index.m on color input).
enum class Luma { rec709, rec601 };
Luma parse_luma(const std::string& name, const std::string& where);
std::vector<float> luma_plane(const Image& image, Luma luma);

struct RegionScore {
  uint64_t pixels = 0;
  double mse = 0, psnr = 0;   ///< psnr is +inf for identical regions (null in JSON)
  uint64_t ssim_windows = 0;  ///< valid 11 x 11 windows centered in the region
  double ssim = 0;            ///< NaN without windows (null in JSON)
  nlohmann::json to_json() const;
};

struct DistanceBin {
  int lo = 0, hi = 0;  ///< pixels with lo <= distance < hi (hi = -1: no upper end)
  uint64_t pixels = 0;
  double mse = 0, psnr = 0, mean_abs = 0;
};

struct Comparison {
  RegionScore all, interior, boundary;
  double band = 0;
  bool has_boundary = false;      ///< a distance map was given and had seeds
  std::vector<DistanceBin> bins;  ///< one per pixel of distance, the last open-ended
  std::vector<float> error;       ///< per pixel: RMS over R, G, B of a - b
  std::string to_string() const;
  nlohmann::json to_json() const;
};

constexpr int kDistanceBins = 32;

/// `distance`: per pixel, distance to the nearest boundary pixel (distance.hpp), or empty when
/// there is none: then interior = all and the band is empty. Throws InputError on size mismatch.
Comparison compare_images(const Image& a, const Image& b, const std::vector<float>& distance, double band,
                          Luma luma);

}  // namespace splat
