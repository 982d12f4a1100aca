#pragma once
/// A texture: an RGBA image with an addressing mode and a box-filtered MIP pyramid.
///
/// Texture space is in texel units of level 0: texel (i, j) has its center at (i + 1/2, j + 1/2).
/// Level L has its own texel grid; `Level::scale_s` (= width0 / widthL) converts level-0 texel
/// units to level-L units (u_L = u / scale), so a footprint J becomes J scaled row by row.

#include <string>
#include <vector>

#include "core/image/image.hpp"

namespace splat {

/// What a texel index outside [0, size) reads (docs/design.md section 3): nothing (transparent
/// black), the nearest edge texel, the texture repeated, or repeated mirrored (every other copy
/// turned over, glTF's MIRRORED_REPEAT: indices -1 and n read texels 0 and n - 1).
enum class Address { border, clamp, wrap, mirror };
Address parse_address(const std::string& name, const std::string& where);
std::string to_string(Address a);

/// An address mode per axis: s along a row (the texel's column index), t across rows.
struct Addressing {
  Address s = Address::border, t = Address::border;
  Addressing() = default;
  Addressing(Address both) : s(both), t(both) {}  // one mode for both axes
  Addressing(Address s, Address t) : s(s), t(t) {}
  bool operator==(const Addressing&) const = default;
  bool any(Address a) const { return s == a || t == a; }
  bool both(Address a) const { return s == a && t == a; }
};
/// "wrap" where both axes agree, else "[mirror, clamp]".
std::string to_string(const Addressing& a);
/// One mode for both axes ("wrap"), or two, s then t ("mirror,clamp").
Addressing parse_addressing(const std::string& text, const std::string& where);

/// Resolves an index against a size: the in-range index, or -1 for `border` outside.
inline int resolve_index(int i, int n, Address a) {
  if (i >= 0 && i < n) return i;
  switch (a) {
    case Address::border:
      return -1;
    case Address::clamp:
      return i < 0 ? 0 : n - 1;
    case Address::wrap: {
      int m = i % n;
      return m < 0 ? m + n : m;
    }
    case Address::mirror: {
      int m = i % (2 * n);
      if (m < 0) m += 2 * n;
      return m < n ? m : 2 * n - 1 - m;
    }
  }
  return -1;
}

struct TextureLevel {
  int width = 0, height = 0;
  double scale_s = 1, scale_t = 1;  ///< level-0 texels per level-L texel, per axis
  PixelBuffer texels;

  const Rgba& at(int i, int j) const { return texels[static_cast<size_t>(j) * width + i]; }
  /// Texel with addressing; `border` reads transparent black.
  Rgba fetch(int i, int j, const Addressing& a) const {
    int ri = resolve_index(i, width, a.s), rj = resolve_index(j, height, a.t);
    if (ri < 0 || rj < 0) return {};
    return at(ri, rj);
  }
};

class Texture {
 public:
  Texture() = default;
  /// Builds the pyramid (each level a 2x2 box average of the one below, down to 1x1).
  Texture(Image image, Addressing address);

  /// 0 for a texture of no levels (a point cloud's object has none).
  int width() const { return m_levels.empty() ? 0 : m_levels[0].width; }
  int height() const { return m_levels.empty() ? 0 : m_levels[0].height; }
  const Addressing& address() const { return m_address; }
  int level_count() const { return static_cast<int>(m_levels.size()); }
  const TextureLevel& level(int l) const { return m_levels[l]; }
  /// The level-0 image (for filters that build their own structures, e.g. OIIO's).
  Image level0_image() const;
  /// True if every texel holds the same value (a constant material: OBJ `Kd` alone, a glTF
  /// factor alone): then every level, and every point between texels, has that value.
  bool is_uniform() const { return m_uniform; }
  /// The finest level whose texels all hold one value (0 for a uniform texture; the top, of
  /// one texel, at the latest): a checker of 8-texel squares has it at level 4.
  int first_constant_level() const { return m_first_constant; }

  std::string to_string() const;

 private:
  std::vector<TextureLevel> m_levels;
  Addressing m_address;
  bool m_uniform = false;
  int m_first_constant = 0;
};

}  // namespace splat
