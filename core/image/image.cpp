#include "core/image/image.hpp"

#include <fmt/format.h>

namespace splat {

Image::Image(int width, int height, Rgba fill)
    : m_width(width), m_height(height), m_pixels(static_cast<size_t>(width) * height, fill) {}

Image::Image(int width, int height, Uninitialized)
    : m_width(width), m_height(height), m_pixels(static_cast<size_t>(width) * height) {}

PixelBuffer Image::release_pixels() {
  m_width = m_height = 0;
  return std::move(m_pixels);
}

std::string Image::to_string() const {
  return fmt::format("Image({}x{})", m_width, m_height);
}

}  // namespace splat
