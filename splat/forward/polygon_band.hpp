#pragma once
/// The x-extent of a splat's convex screen polygon over horizontal bands of the screen, for the
/// splatter's rows of pixels (its spans). Each edge is clipped to the band, and the extent is
/// the least and greatest x of the clipped edges, four rows' bands at once in GCC's vector
/// type (the same operations on every machine).

#include <algorithm>
#include <cstdint>
#include <limits>

namespace splat {

class PolygonBand {
 public:
  /// Corners (qx[i], qy[i]), i < n <= 8, and qs[i] the dx/dy of the edge into corner i (from
  /// corner i - 1, cyclically), 0 for a level edge.
  PolygonBand(const float* qx, const float* qy, const float* qs, int n) {
    const float inf = std::numeric_limits<float>::infinity();
    for (int i = 0; i < 8; ++i) {
      const int j = i == 0 ? n - 1 : i - 1;
      // A missing edge's y-range is empty, [inf, -inf]: it meets no band.
      m_ax[i] = i < n ? qx[j] : 0, m_ay[i] = i < n ? qy[j] : 0, m_bx[i] = i < n ? qx[i] : 0;
      m_ymin[i] = i < n ? std::min(qy[j], qy[i]) : inf, m_ymax[i] = i < n ? std::max(qy[j], qy[i]) : -inf;
      m_qs[i] = i < n ? qs[i] : 0;
      m_level[i] = i < n && qy[j] == qy[i] ? ~0u : 0u;  // all bits: a mask
    }
    m_groups = n > 4 ? 2 : 1;
  }

  /// The least and greatest x, xl[r] and xr[r], of the polygon over the bands of rows r <
  /// `count`, band r from (first + r + 0.5) - margin to (first + r + 0.5) + margin: each edge
  /// clipped to the band, four bands a step. A band the polygon misses gets xl > xr.
  void extents(int first, int count, float margin, float* xl, float* xr) const {
    using V = float __attribute__((vector_size(16)));
    using I = int __attribute__((vector_size(16)));
    const float inf = std::numeric_limits<float>::infinity();
    const int edges = 4 * m_groups;
    for (int r = 0; r < count; r += 4) {
      const I row = I{0, 1, 2, 3} + (first + r);
      const V center = __builtin_convertvector(row, V) + 0.5f;
      const V ya = center - margin, yb = center + margin;
      V lmin = V{} + inf, rmax = V{} - inf;
      for (int i = 0; i < edges; ++i) {
        const V lo = ya < m_ymin[i] ? V{} + m_ymin[i] : ya, hi = yb > m_ymax[i] ? V{} + m_ymax[i] : yb;
        const auto meets = lo <= hi;
        const V xlo = m_level[i] ? V{} + m_ax[i] : m_ax[i] + (lo - m_ay[i]) * m_qs[i];
        const V xhi = m_level[i] ? V{} + m_bx[i] : m_ax[i] + (hi - m_ay[i]) * m_qs[i];
        const V low = xhi < xlo ? xhi : xlo, high = xlo < xhi ? xhi : xlo;
        lmin = meets ? (low < lmin ? low : lmin) : lmin;
        rmax = meets ? (rmax < high ? high : rmax) : rmax;
      }
      for (int l = 0; l < 4 && r + l < count; ++l) xl[r + l] = lmin[l], xr[r + l] = rmax[l];
    }
  }

 private:
  float m_ax[8], m_ay[8], m_bx[8], m_ymin[8], m_ymax[8], m_qs[8];
  uint32_t m_level[8];
  int m_groups;
};

}  // namespace splat
