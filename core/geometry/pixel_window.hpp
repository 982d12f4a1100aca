#pragma once

#include <algorithm>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace splat {

/// A crop window of a camera's image (Camera::window_or_whole): the pixels [x0, x1) x [y0, y1), in the whole
/// image's coordinates. A windowed render computes these pixels as the whole render does (every pixel centre,
/// edge test and splat in the whole image's coordinates) and keeps them alone, so they are the same bytes as
/// those pixels of the whole render. Empty (the default): the whole image.
struct PixelWindow {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
  bool operator==(const PixelWindow&) const = default;
};

/// `w` in the coordinates of a buffer holding the pixels of `frame` (w inside frame): the part of
/// the frame's planes to crop.
inline PixelWindow relative_to(const PixelWindow& w, const PixelWindow& frame) {
  return {w.x0 - frame.x0, w.y0 - frame.y0, w.x1 - frame.x0, w.y1 - frame.y0};
}

/// "x0,y0,x1,y1" (integers, x1 > x0, y1 > y0); a usage error naming `where` otherwise.
PixelWindow parse_pixel_window(std::string_view text, const std::string& where);

/// A usage error naming `where` unless the window lies inside a width x height image.
void require_window_inside(const PixelWindow& window, int width, int height, const std::string& where);

/// Rows y0 .. y1 - 1, columns x0 .. x1 - 1 of a plane `width` pixels wide, as a plane of the
/// window's size; an empty plane stays empty.
template <class T, class A>
std::vector<T, A> cropped(const std::vector<T, A>& plane, const PixelWindow& w, int width) {
  if (plane.empty()) return {};
  std::vector<T, A> out(static_cast<size_t>(w.width()) * w.height());
  for (int y = w.y0; y < w.y1; ++y)
    std::copy_n(plane.begin() + static_cast<ptrdiff_t>(y) * width + w.x0, w.width(),
                out.begin() + static_cast<ptrdiff_t>(y - w.y0) * w.width());
  return out;
}

}  // namespace splat
