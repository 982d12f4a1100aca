#include "core/measure/comparison.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "core/measure/metrics.hpp"
#include "core/measure/ssim.hpp"

namespace splat {

namespace {

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

struct Accumulator {
  uint64_t pixels = 0, windows = 0;
  double se = 0, ssim = 0, abs = 0;

  RegionScore score() const {
    RegionScore s;
    s.pixels = pixels;
    s.mse = pixels ? se / (3.0 * pixels) : 0;
    s.psnr = pixels ? psnr_from_mse(s.mse) : std::numeric_limits<double>::quiet_NaN();
    s.ssim_windows = windows;
    s.ssim = windows ? ssim / windows : std::numeric_limits<double>::quiet_NaN();
    return s;
  }
};

std::string format_region(const char* name, const RegionScore& s) {
  return fmt::format("{:<9} {:>9} px  MSE {:.4e}  PSNR {:>7.3f} dB  SSIM {:.5f}\n", name, s.pixels, s.mse,
                     s.psnr, s.ssim);
}

}  // namespace

Luma parse_luma(const std::string& name, const std::string& where) {
  if (name == "709" || name == "rec709") return Luma::rec709;
  if (name == "601" || name == "rec601") return Luma::rec601;
  usage_error(where, "unknown luma weights '{}' (valid: 709, 601)", name);
}

std::vector<float> luma_plane(const Image& image, Luma luma) {
  std::vector<float> y(image.pixel_count());
  const bool r709 = luma == Luma::rec709;
  for (size_t i = 0; i < y.size(); ++i) {
    const Rgba& c = image.data()[i];
    y[i] = r709 ? 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b : 0.299f * c.r + 0.587f * c.g + 0.114f * c.b;
  }
  return y;
}

nlohmann::json RegionScore::to_json() const {
  return {{"pixels", pixels},
          {"mse", mse},
          {"psnr_db", finite_or_null(psnr)},
          {"ssim", finite_or_null(ssim)},
          {"ssim_windows", ssim_windows}};
}

std::string Comparison::to_string() const {
  std::string s = format_region("all", all);
  if (has_boundary) {
    s += format_region("interior", interior);
    s += format_region("boundary", boundary);
  }
  return s;
}

nlohmann::json Comparison::to_json() const {
  nlohmann::json j = {{"all", all.to_json()}, {"band_px", band}, {"has_boundary", has_boundary}};
  if (has_boundary) {
    j["interior"] = interior.to_json();
    j["boundary"] = boundary.to_json();
  }
  return j;
}

Comparison compare_images(const Image& a, const Image& b, const std::vector<float>& distance, double band,
                          Luma luma) {
  if (a.width() != b.width() || a.height() != b.height())
    input_error("", "images differ in size: {} vs {}", a.to_string(), b.to_string());
  const int w = a.width(), h = a.height();
  Comparison c;
  c.band = band;
  c.has_boundary = false;
  for (float d : distance) c.has_boundary = c.has_boundary || std::isfinite(d);
  auto in_band = [&](size_t i) { return c.has_boundary && distance[i] <= band; };

  Accumulator all, interior, boundary;
  std::vector<Accumulator> bins(kDistanceBins + 1);
  c.error.resize(a.pixel_count());
  for (size_t i = 0; i < a.pixel_count(); ++i) {
    double se = 0, abs = 0;
    for (int ch = 0; ch < 3; ++ch) {
      const double d = static_cast<double>(a.data()[i][ch]) - b.data()[i][ch];
      se += d * d;
      abs += std::abs(d);
    }
    c.error[i] = static_cast<float>(std::sqrt(se / 3));
    Accumulator& region = in_band(i) ? boundary : interior;
    for (Accumulator* acc : {&all, &region}) ++acc->pixels, acc->se += se, acc->abs += abs;
    if (c.has_boundary) {
      const float d = distance[i];
      Accumulator& bin =
          bins[std::isfinite(d) ? std::min<int>(static_cast<int>(d), kDistanceBins) : kDistanceBins];
      ++bin.pixels, bin.se += se, bin.abs += abs;
    }
  }

  const SsimMap map = ssim_map(luma_plane(a, luma), luma_plane(b, luma), w, h);
  for (int j = 0; j < map.height; ++j)
    for (int i = 0; i < map.width; ++i) {
      const size_t p = static_cast<size_t>(j + SsimMap::kRadius) * w + i + SsimMap::kRadius;
      const double v = map.at(i, j);
      Accumulator& region = in_band(p) ? boundary : interior;
      for (Accumulator* acc : {&all, &region}) ++acc->windows, acc->ssim += v;
    }

  c.all = all.score();
  c.interior = interior.score();
  c.boundary = boundary.score();
  if (c.has_boundary)
    for (int k = 0; k <= kDistanceBins; ++k) {
      DistanceBin bin;
      bin.lo = k;
      bin.hi = k < kDistanceBins ? k + 1 : -1;
      const RegionScore s = bins[k].score();
      bin.pixels = s.pixels;
      bin.mse = s.mse;
      bin.psnr = s.psnr;
      bin.mean_abs = bins[k].pixels ? bins[k].abs / (3.0 * bins[k].pixels) : 0;
      c.bins.push_back(bin);
    }
  return c;
}

}  // namespace splat
