#pragma once
/// A linear-float RGBA image, row-major, y down; pixel (px, py) has its center at (px+1/2, py+1/2).

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "core/base/huge_pages.hpp"
#include "core/geometry/pixel_window.hpp"

namespace splat {

/// One RGBA value. 16 bytes, so that texel loops vectorize to one SSE register per texel.
/// Trivial (no member initializers), so big buffers need not be zeroed before they are written:
/// `Rgba{}` is zero, `Rgba c;` is not.
struct alignas(16) Rgba {
  float r, g, b, a;

  Rgba& operator+=(const Rgba& o) {
    r += o.r, g += o.g, b += o.b, a += o.a;
    return *this;
  }
  friend Rgba operator*(const Rgba& c, float w) { return {c.r * w, c.g * w, c.b * w, c.a * w}; }
  friend Rgba operator+(const Rgba& x, const Rgba& y) { return {x.r + y.r, x.g + y.g, x.b + y.b, x.a + y.a}; }
  float operator[](int i) const { return (&r)[i]; }
  float& operator[](int i) { return (&r)[i]; }
};

using PixelBuffer = std::vector<Rgba, HugePageAllocator<Rgba>>;

class Image {
 public:
  Image() = default;
  Image(int width, int height, Rgba fill = Rgba{});
  /// Pixels left unset, for a caller that writes every one of them (in parallel: each thread
  /// then faults in, and the kernel clears, its own pages).
  struct Uninitialized {};
  Image(int width, int height, Uninitialized);

  int width() const { return m_width; }
  int height() const { return m_height; }
  size_t pixel_count() const { return m_pixels.size(); }
  bool empty() const { return m_pixels.empty(); }

  Rgba& at(int x, int y) { return m_pixels[static_cast<size_t>(y) * m_width + x]; }
  const Rgba& at(int x, int y) const { return m_pixels[static_cast<size_t>(y) * m_width + x]; }
  Rgba* data() { return m_pixels.data(); }
  const Rgba* data() const { return m_pixels.data(); }
  Rgba* row(int y) { return m_pixels.data() + static_cast<size_t>(y) * m_width; }
  const Rgba* row(int y) const { return m_pixels.data() + static_cast<size_t>(y) * m_width; }
  /// The window's pixels as an image of its size (the window lies inside this image).
  Image cropped(const PixelWindow& w) const {
    Image out(w.width(), w.height(), Uninitialized{});
    for (int y = w.y0; y < w.y1; ++y) std::copy_n(row(y) + w.x0, w.width(), out.row(y - w.y0));
    return out;
  }

  std::string to_string() const;
  /// Gives up the pixels (the image is left empty), to move them without a copy.
  PixelBuffer release_pixels();

 private:
  int m_width = 0, m_height = 0;
  PixelBuffer m_pixels;
};

/// Luminance (Rec. 709 weights) of a linear color.
inline float luminance(const Rgba& c) {
  return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}

}  // namespace splat
