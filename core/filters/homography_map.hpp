#pragma once
/// The ScreenMap of a 2D warp: each output pixel center through the homography (Eq. 1) with its
/// exact Jacobian (Eq. 2). Pixels on or beyond the horizon (w <= 0) or whose values are not
/// finite are invalid: they get the border value and are counted, never NaN.

#include "core/filters/filter.hpp"
#include "core/geometry/homography.hpp"

namespace splat {

class HomographyMap : public ScreenMap {
 public:
  explicit HomographyMap(const Homography& h) : m_h(h) {}

  void map_span(int y, int x0, int x1, TexelQuery* out) const override {
    for (int x = x0; x < x1; ++x) {
      const Vec2 p(x + 0.5, y + 0.5);
      TexelQuery& q = out[x - x0];
      const Homography::Mapped m = m_h.map_with_jacobian(p, q.jacobian);
      q.valid = m.w > 0 && m.u.allFinite();
      if (!q.valid) continue;
      q.u = m.u;
      q.valid = q.jacobian.allFinite();
    }
  }
  bool map_point(const Vec2& x, Vec2* u) const override {
    const Homography::Mapped m = m_h.map(x);
    *u = m.u;
    return m.w > 0 && m.u.allFinite();
  }

 private:
  Homography m_h;
};

}  // namespace splat
