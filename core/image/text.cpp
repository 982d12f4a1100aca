#include "core/image/text.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <mutex>
#include <vector>

#include <ft2build.h>
#include FT_FREETYPE_H

#include "core/base/error.hpp"

namespace splat {

namespace fs = std::filesystem;

namespace {

// "DejaVuSans" -> the first NAME.ttf under the usual font folders; a path stays itself.
std::string find_font(const std::string& name) {
  std::error_code ec;
  if (name.find('/') != std::string::npos) return fs::is_regular_file(name, ec) ? name : "";
  std::vector<fs::path> folders;
  if (const char* env = std::getenv("OPENIMAGEIO_FONTS")) folders.emplace_back(env);
  if (const char* home = std::getenv("HOME")) {
    folders.push_back(fs::path(home) / "fonts");
    folders.push_back(fs::path(home) / ".fonts");
    folders.push_back(fs::path(home) / ".local/share/fonts");
  }
  folders.emplace_back("/usr/share/fonts");
  folders.emplace_back("/usr/local/share/fonts");
  for (const fs::path& folder : folders) {
    if (!fs::is_directory(folder, ec)) continue;
    for (auto it =
             fs::recursive_directory_iterator(folder, fs::directory_options::skip_permission_denied, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
      if (it->path().filename() == name + ".ttf") return it->path().string();
  }
  return "";
}

// UTF-8 to code points; a malformed byte stands for itself.
std::vector<char32_t> code_points(const std::string& text) {
  std::vector<char32_t> out;
  for (size_t i = 0; i < text.size();) {
    const unsigned char c = text[i];
    const int n = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 1;
    char32_t cp = n == 1 ? c : c & (0x7F >> n);
    bool ok = i + n <= text.size();
    for (int k = 1; ok && k < n; ++k) {
      ok = (static_cast<unsigned char>(text[i + k]) >> 6) == 2;
      cp = cp << 6 | (text[i + k] & 0x3F);
    }
    out.push_back(ok ? cp : c);
    i += ok ? n : 1;
  }
  return out;
}

}  // namespace

struct Font::State {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  std::mutex mutex;  // a face renders one glyph at a time
};

Font::Font(const std::string& name) : m_state(new State) {
  const std::string path = find_font(name);
  if (path.empty() || FT_Init_FreeType(&m_state->library) ||
      FT_New_Face(m_state->library, path.c_str(), 0, &m_state->face)) {
    if (m_state->library) FT_Done_FreeType(m_state->library);
    delete m_state;
    input_error("font " + name,
                "cannot render text: font not found or unreadable (install fonts-dejavu-core)");
  }
}

Font::~Font() {
  FT_Done_Face(m_state->face);
  FT_Done_FreeType(m_state->library);
  delete m_state;
}

TextBox Font::measure(const std::string& text, int size) const {
  std::lock_guard lock(m_state->mutex);
  FT_Face face = m_state->face;
  TextBox box{std::numeric_limits<int>::max(), std::numeric_limits<int>::max(),
              std::numeric_limits<int>::min(), std::numeric_limits<int>::min()};
  if (FT_Set_Pixel_Sizes(face, 0, size)) return {};
  int x = 0, y = 0;
  for (char32_t c : code_points(text)) {
    if (c == '\n') {
      x = 0, y += size;
      continue;
    }
    if (FT_Load_Char(face, c, FT_LOAD_RENDER)) continue;
    const FT_GlyphSlot g = face->glyph;
    // One pixel past the bitmap on the right and below, as OpenImageIO's text_size counts.
    box.x0 = std::min(box.x0, x + g->bitmap_left);
    box.x1 = std::max(box.x1, x + g->bitmap_left + static_cast<int>(g->bitmap.width) + 1);
    box.y0 = std::min(box.y0, y - g->bitmap_top);
    box.y1 = std::max(box.y1, y - g->bitmap_top + static_cast<int>(g->bitmap.rows) + 1);
    x += static_cast<int>(g->advance.x >> 6);
  }
  return box.x0 == std::numeric_limits<int>::max() ? TextBox{} : box;
}

void Font::draw(TextCanvas canvas, int x, int y, const std::string& text, int size, const float* ink,
                TextAlign align) const {
  const TextBox box = measure(text, size);
  if (box.empty()) return;
  if (align == TextAlign::center) {
    x -= box.width() / 2 + box.x0;
    y -= box.height() / 2 + box.y0;
  }
  // Coverage first (a later glyph's bitmap replaces an earlier one's where they overlap), then
  // one composite per pixel.
  const int cw = box.width(), ch = box.height();
  std::vector<float> coverage(static_cast<size_t>(cw) * ch, 0.0f);
  {
    std::lock_guard lock(m_state->mutex);
    FT_Face face = m_state->face;
    FT_Set_Pixel_Sizes(face, 0, size);
    int px = 0, py = 0;
    for (char32_t c : code_points(text)) {
      if (c == '\r') continue;
      if (c == '\n') {
        px = 0, py += size;
        continue;
      }
      if (FT_Load_Char(face, c, FT_LOAD_RENDER)) continue;
      const FT_GlyphSlot g = face->glyph;
      for (int j = 0; j < static_cast<int>(g->bitmap.rows); ++j)
        for (int i = 0; i < static_cast<int>(g->bitmap.width); ++i) {
          const int cx = px + g->bitmap_left + i - box.x0, cy = py - g->bitmap_top + j - box.y0;
          if (cx >= 0 && cx < cw && cy >= 0 && cy < ch)
            coverage[static_cast<size_t>(cy) * cw + cx] = g->bitmap.buffer[g->bitmap.pitch * j + i] / 255.0f;
        }
      px += static_cast<int>(g->advance.x >> 6);
    }
  }
  for (int cy = 0; cy < ch; ++cy) {
    const int ty = y + box.y0 + cy;
    if (ty < 0 || ty >= canvas.height) continue;
    for (int cx = 0; cx < cw; ++cx) {
      const int tx = x + box.x0 + cx;
      if (tx < 0 || tx >= canvas.width) continue;
      const float a = coverage[static_cast<size_t>(cy) * cw + cx];
      float* p = canvas.pixels + (static_cast<size_t>(ty) * canvas.width + tx) * canvas.channels;
      for (int c = 0; c < canvas.channels; ++c) p[c] = a * ink[c] + (1.0f - a) * p[c];
    }
  }
}

}  // namespace splat
