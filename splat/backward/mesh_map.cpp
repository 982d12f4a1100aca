#include "splat/backward/mesh_map.hpp"

namespace splat {

std::vector<Homography> face_homographies(const GBuffer& g, const std::vector<const TriangleMesh*>& meshes,
                                          const std::vector<std::pair<int, int>>& texture_sizes) {
  std::vector<Homography> maps;
  maps.reserve(g.faces.size());
  for (const ScreenFace& sf : g.faces) {
    const TriangleMesh& mesh = *meshes[sf.object];
    const auto [w, h] = texture_sizes[sf.object];
    Mat3 u;
    for (int k = 0; k < 3; ++k) {
      const Vec2 t = uv_to_texel(mesh.uvs[sf.face][k], w, h);
      u.col(k) = Vec3(t.x(), t.y(), 1);
    }
    maps.emplace_back(u * sf.screen_to_bary);
  }
  return maps;
}

}  // namespace splat
