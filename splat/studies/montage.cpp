#include "splat/studies/montage.hpp"

#include <algorithm>

#include <vector>

#include "core/image/text.hpp"

namespace splat {

namespace {

constexpr int kTitleSize = 18, kCaptionSize = 14, kStrip = 48, kGap = 6;

void frame(Image& img, int x0, int y0, int x1, int y1, const Rgba& c) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0), x1 = std::min(x1, img.width()), y1 = std::min(y1, img.height());
  for (int x = x0; x < x1; ++x) img.at(x, y0) = img.at(x, y1 - 1) = c;
  for (int y = y0; y < y1; ++y) img.at(x0, y) = img.at(x1 - 1, y) = c;
}

// The largest font size up to `size` at which `text` fits in `width` pixels (at least 8).
int fitting_size(const Font& font, const std::string& text, int size, int width) {
  for (; size > 8; --size) {
    const TextBox box = font.measure(text, size);
    if (box.empty() || box.width() <= width) break;
  }
  return size;
}

}  // namespace

void add_inset(Image& image, const Tile& region, int factor) {
  const int iw = region.width() * factor, ih = region.height() * factor;
  const int ox = image.width() - iw - 4, oy = image.height() - ih - 4;
  if (ox < 0 || oy < 0) return;
  const Image source = image;
  for (int y = 0; y < ih; ++y)
    for (int x = 0; x < iw; ++x) {
      Rgba c = source.at(region.x0 + x / factor, region.y0 + y / factor);
      c.a = 1;
      image.at(ox + x, oy + y) = c;
    }
  const Rgba white{1, 1, 1, 1}, yellow{1, 0.8f, 0, 1};
  frame(image, ox - 1, oy - 1, ox + iw + 1, oy + ih + 1, white);
  frame(image, region.x0 - 1, region.y0 - 1, region.x1 + 1, region.y1 + 1, yellow);
}

Image make_montage(const std::vector<Panel>& panels, int columns) {
  int cw = 0, ch = 0;
  for (const Panel& p : panels) cw = std::max(cw, p.image.width()), ch = std::max(ch, p.image.height());
  columns = std::max(1, std::min<int>(columns, static_cast<int>(panels.size())));
  const int rows = (static_cast<int>(panels.size()) + columns - 1) / columns;
  const int w = columns * (cw + kGap) + kGap, h = rows * (ch + kStrip + kGap) + kGap;
  Image out(w, h, Image::Uninitialized{});
  std::fill(out.data(), out.data() + out.pixel_count(), Rgba{0.02f, 0.02f, 0.025f, 1});
  const Font font("DejaVuSans");
  const TextCanvas canvas{&out.data()[0].r, w, h, 4};
  for (size_t k = 0; k < panels.size(); ++k) {
    const int x0 = kGap + static_cast<int>(k % columns) * (cw + kGap);
    const int y0 = kGap + static_cast<int>(k / columns) * (ch + kStrip + kGap);
    const Image& img = panels[k].image;
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x) {
        Rgba c = img.at(x, y);
        c.a = 1;
        out.at(x0 + x, y0 + y) = c;
      }
    const float white[4] = {1, 1, 1, 1}, gray[4] = {0.6f, 0.6f, 0.6f, 1};
    // Shrunk to the cell's width, so labels of narrow panels do not run into their neighbours.
    font.draw(canvas, x0 + 4, y0 + img.height() + 4 + kTitleSize, panels[k].title,
              fitting_size(font, panels[k].title, kTitleSize, cw - 8), white);
    if (!panels[k].caption.empty())
      font.draw(canvas, x0 + 4, y0 + img.height() + 8 + kTitleSize + kCaptionSize, panels[k].caption,
                fitting_size(font, panels[k].caption, kCaptionSize, cw - 8), gray);
  }
  return out;
}

}  // namespace splat
