#include "core/filters/filter.hpp"

namespace splat {

void AffineMap::map_span(int y, int x0, int x1, TexelQuery* out) const {
  for (int x = x0; x < x1; ++x) {
    Vec2 p(x + 0.5, y + 0.5);
    out[x - x0] = {m_u0 + m_j * (p - m_x0), m_j, true};
  }
}

bool AffineMap::map_point(const Vec2& x, Vec2* u) const {
  *u = m_u0 + m_j * (x - m_x0);
  return true;
}

Rgba Filter::lookup(const Texture& texture, const Vec2& u, const Mat2& jacobian) const {
  // Render pixel (0, 0), whose center (1/2, 1/2) maps to u.
  AffineMap map(Vec2(0.5, 0.5), u, jacobian);
  Image out(1, 1);
  FilterStats stats;
  render(texture, map, Tile{0, 0, 1, 1}, out, stats);
  return out.at(0, 0);
}

}  // namespace splat
