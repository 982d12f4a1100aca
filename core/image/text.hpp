#pragma once
/// Text drawn with FreeType (the text texture, the montages' labels). Glyphs are rendered at a
/// pixel height, placed along the pen by their advances (no kerning), and composited by their
/// coverage: pixel = coverage * ink + (1 - coverage) * pixel. This is the pixel model of
/// OpenImageIO's render_text, so the textures and montages keep their pixels.

#include <string>

namespace splat {

/// The pixels a text covers relative to its pen position (x0 <= x < x1, y0 <= y < y1, y down,
/// the pen on the baseline); empty when nothing could be drawn.
struct TextBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
};

/// A float image to draw into: `channels` interleaved values per pixel, rows top down.
struct TextCanvas {
  float* pixels;
  int width, height, channels;
};

enum class TextAlign { baseline_left, center };

/// A font by name: "DejaVuSans" is DejaVuSans.ttf in the system's font folders, a path is
/// itself. An InputError names the font when it cannot be found or opened.
class Font {
 public:
  explicit Font(const std::string& name);
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  /// The box of `text` (UTF-8; '\n' starts a line `size` pixels lower) at `size` pixels.
  TextBox measure(const std::string& text, int size) const;
  /// Draws `text` in `ink` (one value per channel) at (x, y): the pen's start on the baseline, or
  /// the centre of the text's box.
  void draw(TextCanvas canvas, int x, int y, const std::string& text, int size, const float* ink,
            TextAlign align = TextAlign::baseline_left) const;

 private:
  struct State;
  State* m_state;
};

}  // namespace splat
