#pragma once
/// The x-extent of a splat's convex screen polygon over a horizontal band of the screen, for
/// the splatter's rows of pixels (its spans). Each edge is clipped to the band, and the extent
/// is the least and greatest x of the clipped edges: in SSE2 four edges a step, the scalar
/// definition's operations per edge, so the extents (and the splats) are the same either way
/// for a polygon with finite corners.

#include <algorithm>
#include <cstdint>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

  /// extent() for `count` bands at once, band r from (first + r + 0.5) - margin to
  /// (first + r + 0.5) + margin: four bands a step across the polygon's edges, each the same
  /// operations as extent()'s, so the same x. A band the polygon misses gets xl > xr.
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

  /// The least and greatest x of the polygon over ya <= y <= yb; false if it misses the band.
  bool extent(float ya, float yb, float& xl, float& xr) const {
    const float inf = std::numeric_limits<float>::infinity();
#if defined(__SSE2__)
    const __m128 vya = _mm_set1_ps(ya), vyb = _mm_set1_ps(yb), vinf = _mm_set1_ps(inf);
    __m128 lmin = vinf, rmax = _mm_set1_ps(-inf);
    for (int g = 0; g < m_groups; ++g) {
      const int o = 4 * g;
      // The edge's part in the band: y from lo to hi.
      const __m128 lo = _mm_max_ps(_mm_loadu_ps(m_ymin + o), vya),
                   hi = _mm_min_ps(_mm_loadu_ps(m_ymax + o), vyb);
      const __m128 meets = _mm_cmple_ps(lo, hi);
      const __m128 ax = _mm_loadu_ps(m_ax + o), ay = _mm_loadu_ps(m_ay + o), qs = _mm_loadu_ps(m_qs + o);
      const __m128 level = _mm_castsi128_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(m_level + o)));
      const __m128 xlo = select(level, ax, _mm_add_ps(ax, _mm_mul_ps(_mm_sub_ps(lo, ay), qs)));
      const __m128 xhi =
          select(level, _mm_loadu_ps(m_bx + o), _mm_add_ps(ax, _mm_mul_ps(_mm_sub_ps(hi, ay), qs)));
      lmin = _mm_min_ps(lmin, select(meets, _mm_min_ps(xlo, xhi), vinf));
      rmax = _mm_max_ps(rmax, select(meets, _mm_max_ps(xlo, xhi), _mm_set1_ps(-inf)));
    }
    lmin = _mm_min_ps(lmin, _mm_shuffle_ps(lmin, lmin, _MM_SHUFFLE(1, 0, 3, 2)));
    lmin = _mm_min_ps(lmin, _mm_shuffle_ps(lmin, lmin, _MM_SHUFFLE(2, 3, 0, 1)));
    rmax = _mm_max_ps(rmax, _mm_shuffle_ps(rmax, rmax, _MM_SHUFFLE(1, 0, 3, 2)));
    rmax = _mm_max_ps(rmax, _mm_shuffle_ps(rmax, rmax, _MM_SHUFFLE(2, 3, 0, 1)));
    xl = _mm_cvtss_f32(lmin), xr = _mm_cvtss_f32(rmax);
#else
    xl = inf, xr = -inf;
    for (int i = 0; i < 4 * m_groups; ++i) {
      const float lo = std::max(m_ymin[i], ya), hi = std::min(m_ymax[i], yb);
      if (lo > hi) continue;
      const float xlo = m_level[i] ? m_ax[i] : m_ax[i] + (lo - m_ay[i]) * m_qs[i];
      const float xhi = m_level[i] ? m_bx[i] : m_ax[i] + (hi - m_ay[i]) * m_qs[i];
      xl = std::min({xl, xlo, xhi}), xr = std::max({xr, xlo, xhi});
    }
#endif
    return xl <= xr;
  }

 private:
#if defined(__SSE2__)
  static __m128 select(__m128 mask, __m128 a, __m128 b) {
    return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b));
  }
#endif

  float m_ax[8], m_ay[8], m_bx[8], m_ymin[8], m_ymax[8], m_qs[8];
  uint32_t m_level[8];
  int m_groups;
};

}  // namespace splat
