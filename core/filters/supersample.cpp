#include "core/filters/supersample.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "core/base/hash.hpp"

namespace splat {

namespace {

double unit_jitter(int px, int py, int k) {
  uint32_t h =
      hash32(static_cast<uint32_t>(px) * 0x9e3779b1U ^ hash32(static_cast<uint32_t>(py) + 0x632be5abU) ^
             hash32(static_cast<uint32_t>(k) * 0x85ebca6bU));
  return unit_from_hash(h);
}

constexpr double kGaussianSigma = 0.5;
constexpr double kGaussianRadius = 3 * kGaussianSigma;

}  // namespace

SupersampleFilter::SupersampleFilter(int n, PixelFilter pixel, Reconstruction reconstruction, bool jitter)
    : m_n(n),
      m_pixel(pixel),
      m_reconstruction(reconstruction),
      m_jitter(jitter),
      m_lanczos3(std::make_shared<WindowedSinc>(3, Window::lanczos)),
      m_lanczos4(std::make_shared<WindowedSinc>(4, Window::lanczos)) {}

std::string SupersampleFilter::to_string() const {
  static const char* pixel[] = {"gaussian", "lanczos3", "box"};
  return fmt::format("supersample:n={},pixel={},recon={},jitter={}", m_n, pixel[static_cast<int>(m_pixel)],
                     m_reconstruction == Reconstruction::catmull_rom ? "catmull-rom" : "lanczos4", m_jitter);
}

double SupersampleFilter::pixel_radius() const {
  switch (m_pixel) {
    case PixelFilter::gaussian:
      return kGaussianRadius;
    case PixelFilter::lanczos3:
      return 3;
    case PixelFilter::box:
      return 0.5;
  }
  return 0.5;
}

double SupersampleFilter::pixel_weight(double d) const {
  switch (m_pixel) {
    case PixelFilter::gaussian:
      return std::max(0.0, gaussian(d, kGaussianSigma) - gaussian(kGaussianRadius, kGaussianSigma));
    case PixelFilter::lanczos3:
      return m_lanczos3->exact(d);
    case PixelFilter::box:
      return box(static_cast<float>(d));
  }
  return 0;
}

Rgba SupersampleFilter::reconstruct(const Texture& texture, const Vec2& u) const {
  const TextureLevel& level = texture.level(0);
  const int taps = m_reconstruction == Reconstruction::catmull_rom ? 2 : 4;
  const int is = static_cast<int>(std::floor(u.x() - 0.5)), it = static_cast<int>(std::floor(u.y() - 0.5));
  double ws[8], wt[8];
  double sum_s = 0, sum_t = 0;
  for (int k = 0; k < 2 * taps; ++k) {
    const double ds = is - taps + 1 + k + 0.5 - u.x(), dt = it - taps + 1 + k + 0.5 - u.y();
    ws[k] = taps == 2 ? catmull_rom(ds) : m_lanczos4->exact(ds);
    wt[k] = taps == 2 ? catmull_rom(dt) : m_lanczos4->exact(dt);
    sum_s += ws[k], sum_t += wt[k];
  }
  double acc[4] = {0, 0, 0, 0};
  for (int b = 0; b < 2 * taps; ++b) {
    double racc[4] = {0, 0, 0, 0};
    for (int a = 0; a < 2 * taps; ++a) {
      const Rgba c = level.fetch(is - taps + 1 + a, it - taps + 1 + b, texture.address());
      for (int ch = 0; ch < 4; ++ch) racc[ch] += ws[a] * c[ch];
    }
    for (int ch = 0; ch < 4; ++ch) acc[ch] += wt[b] * racc[ch];
  }
  const double inv = 1 / (sum_s * sum_t);  // Lanczos-4 taps sum to about, not exactly, 1
  return {static_cast<float>(acc[0] * inv), static_cast<float>(acc[1] * inv),
          static_cast<float>(acc[2] * inv), static_cast<float>(acc[3] * inv)};
}

void SupersampleFilter::render(const Texture& texture, const ScreenMap& map, const Tile& tile, TileOutput out,
                               FilterStats& stats) const {
  const double r = pixel_radius();
  const int pad = static_cast<int>(std::ceil(r));
  const int tw = tile.width(), th = tile.height();
  std::vector<double> sum_wc(static_cast<size_t>(tw) * th * 4, 0.0), sum_w(static_cast<size_t>(tw) * th, 0.0);

  // Undersampling: texels per pixel along the longer screen axis above n.
  std::vector<TexelQuery> queries(tw);
  for (int y = tile.y0; y < tile.y1; ++y) {
    map.map_span(y, tile.x0, tile.x1, queries.data());
    for (const TexelQuery& q : queries) {
      ++stats.lookups;
      if (!q.valid) {
        ++stats.invalid;
        continue;
      }
      if (std::max(q.jacobian.col(0).norm(), q.jacobian.col(1).norm()) > m_n) ++stats.undersampled;
    }
  }

  const double inv_n = 1.0 / m_n;
  double wx[16], wy[16];
  for (int py = tile.y0 - pad; py < tile.y1 + pad; ++py) {
    for (int px = tile.x0 - pad; px < tile.x1 + pad; ++px) {
      for (int b = 0; b < m_n; ++b) {
        for (int a = 0; a < m_n; ++a) {
          const int k = b * m_n + a;
          const double jx = m_jitter ? unit_jitter(px, py, 2 * k) : 0.5;
          const double jy = m_jitter ? unit_jitter(px, py, 2 * k + 1) : 0.5;
          const Vec2 p(px + (a + jx) * inv_n, py + (b + jy) * inv_n);
          // Pixels (qx, qy) whose centers lie within r of p along both axes.
          const int qx0 = std::max(tile.x0, static_cast<int>(std::ceil(p.x() - 0.5 - r)));
          const int qx1 = std::min(tile.x1 - 1, static_cast<int>(std::floor(p.x() - 0.5 + r)));
          const int qy0 = std::max(tile.y0, static_cast<int>(std::ceil(p.y() - 0.5 - r)));
          const int qy1 = std::min(tile.y1 - 1, static_cast<int>(std::floor(p.y() - 0.5 + r)));
          if (qx1 < qx0 || qy1 < qy0) continue;
          // A sample that maps nowhere (beyond the horizon, another surface) carries no weight:
          // the reference is the color of what the map covers; coverage is alpha's business.
          Vec2 u;
          if (!map.map_point(p, &u)) continue;
          const Rgba c = reconstruct(texture, u);
          stats.texels += m_reconstruction == Reconstruction::catmull_rom ? 16 : 64;
          for (int qx = qx0; qx <= qx1; ++qx) wx[qx - qx0] = pixel_weight(qx + 0.5 - p.x());
          for (int qy = qy0; qy <= qy1; ++qy) wy[qy - qy0] = pixel_weight(qy + 0.5 - p.y());
          for (int qy = qy0; qy <= qy1; ++qy) {
            for (int qx = qx0; qx <= qx1; ++qx) {
              const double w = wx[qx - qx0] * wy[qy - qy0];
              const size_t i = static_cast<size_t>(qy - tile.y0) * tw + (qx - tile.x0);
              sum_w[i] += w;
              for (int ch = 0; ch < 4; ++ch) sum_wc[4 * i + ch] += w * c[ch];
            }
          }
        }
      }
    }
  }
  for (int y = tile.y0; y < tile.y1; ++y) {
    for (int x = tile.x0; x < tile.x1; ++x) {
      const size_t i = static_cast<size_t>(y - tile.y0) * tw + (x - tile.x0);
      Rgba c{};
      if (std::abs(sum_w[i]) > 1e-12)
        for (int ch = 0; ch < 4; ++ch) c[ch] = static_cast<float>(sum_wc[4 * i + ch] / sum_w[i]);
      out.at(x, y) = c;
    }
  }
}

PixelFilter parse_pixel_filter(const std::string& name, const std::string& where) {
  if (name == "gaussian") return PixelFilter::gaussian;
  if (name == "lanczos3") return PixelFilter::lanczos3;
  if (name == "box") return PixelFilter::box;
  usage_error(where, "unknown pixel filter '{}' (valid: gaussian, lanczos3, box)", name);
}

Reconstruction parse_reconstruction(const std::string& name, const std::string& where) {
  if (name == "catmull-rom") return Reconstruction::catmull_rom;
  if (name == "lanczos4") return Reconstruction::lanczos4;
  usage_error(where, "unknown reconstruction '{}' (valid: catmull-rom, lanczos4)", name);
}

FilterEntry supersample_entry() {
  return {"supersample",
          "the reference: n x n stratified samples per pixel through the exact map",
          {{"n", 16, "samples per pixel along each axis"},
           {"pixel", "gaussian", "pixel filter: gaussian (sigma 1/2 px), lanczos3, box"},
           {"recon", "catmull-rom", "texture reconstruction: catmull-rom, lanczos4"},
           {"jitter", true, "jitter each sample inside its stratum (false: stratum centers)"}},
          [](const Params& p) -> std::unique_ptr<Filter> {
            return std::make_unique<SupersampleFilter>(
                p.integer_in("n", 1, 64),
                parse_pixel_filter(p.choice("pixel", {"gaussian", "lanczos3", "box"}), p.where()),
                parse_reconstruction(p.choice("recon", {"catmull-rom", "lanczos4"}), p.where()),
                p.flag("jitter"));
          }};
}

}  // namespace splat
