#pragma once
/// The ScreenMap of one object in a rasterized scene: a pixel whose visible face belongs to the
/// object maps through that face's homography H = [U; 1] M^-1 (U its corners in texel units,
/// M^-1 from the rasterizer), which is exact on a planar triangle seen by a pinhole camera
/// (paper Eq. 1), and so is its Jacobian (Eq. 2). Other pixels are invalid.

#include <vector>

#include "core/filters/filter.hpp"
#include "core/geometry/homography.hpp"
#include "mesh/raster/raster.hpp"

namespace splat {

/// H of every face in the G-buffer for the textures of its object (sizes per object).
std::vector<Homography> face_homographies(const GBuffer& g, const std::vector<const TriangleMesh*>& meshes,
                                          const std::vector<std::pair<int, int>>& texture_sizes);

class MeshScreenMap : public ScreenMap {
 public:
  MeshScreenMap(const GBuffer& g, const std::vector<Homography>& maps, int object)
      : m_g(g), m_maps(maps), m_object(object) {}

  void map_span(int y, int x0, int x1, TexelQuery* out) const override {
    for (int x = x0; x < x1; ++x) out[x - x0] = query(m_g.face_at(x, y), Vec2(x + 0.5, y + 0.5));
  }
  /// The face seen at the pixel containing x (a supersampler's samples inside one pixel share
  /// its face: coverage inside a pixel is the reference renderer's business).
  bool map_point(const Vec2& x, Vec2* u) const override {
    const int px = std::clamp(static_cast<int>(std::floor(x.x())), m_g.frame.x0, m_g.frame.x1 - 1);
    const int py = std::clamp(static_cast<int>(std::floor(x.y())), m_g.frame.y0, m_g.frame.y1 - 1);
    const int32_t f = m_g.face_at(px, py);
    if (f < 0 || m_g.faces[f].object != m_object) return false;
    const Homography::Mapped m = m_maps[f].map(x);
    *u = m.u;
    return m.w > 0 && m.u.allFinite();
  }

 private:
  TexelQuery query(int32_t f, const Vec2& x) const {
    TexelQuery q;
    if (f < 0 || m_g.faces[f].object != m_object) return q;
    const Homography::Mapped m = m_maps[f].map_with_jacobian(x, q.jacobian);
    if (!(m.w > 0) || !m.u.allFinite()) return q;
    q.u = m.u;
    q.valid = q.jacobian.allFinite();
    return q;
  }

  const GBuffer& m_g;
  const std::vector<Homography>& m_maps;
  int m_object;
};

}  // namespace splat
