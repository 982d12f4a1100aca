#include "core/geometry/pixel_window.hpp"

#include <charconv>

#include "core/base/error.hpp"

namespace splat {

PixelWindow parse_pixel_window(std::string_view text, const std::string& where) {
  int v[4];
  const char* p = text.data();
  const char* end = text.data() + text.size();
  for (int k = 0; k < 4; ++k) {
    const auto [next, ec] = std::from_chars(p, end, v[k]);
    const bool last = k == 3;
    if (ec != std::errc() || (last ? next != end : (next == end || *next != ',')))
      usage_error(where, "'{}' is not a window: give x0,y0,x1,y1, four integers (pixels [x0, x1) x [y0, y1))",
                  text);
    p = last ? next : next + 1;
  }
  const PixelWindow w{v[0], v[1], v[2], v[3]};
  if (w.empty()) usage_error(where, "window {} holds no pixel: x1 must exceed x0 and y1 exceed y0", text);
  return w;
}

void require_window_inside(const PixelWindow& w, int width, int height, const std::string& where) {
  if (w.x0 < 0 || w.y0 < 0 || w.x1 > width || w.y1 > height)
    usage_error(where, "window {},{},{},{} reaches outside the {}x{} image", w.x0, w.y0, w.x1, w.y1, width,
                height);
}

}  // namespace splat
