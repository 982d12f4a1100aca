#include "mesh/connectivity.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace splat {

std::vector<uint8_t> open_edges(const TriangleMesh& mesh) {
  const size_t n = mesh.face_count();
  std::vector<uint8_t> open(n, 7);
  if (!mesh.has_uvs()) return open;
  struct Edge {
    int a, b;  // vertex indices, a < b
    uint32_t face;
    uint8_t e;
  };
  std::vector<Edge> edges;
  edges.reserve(3 * n);
  for (size_t f = 0; f < n; ++f)
    for (uint8_t e = 0; e < 3; ++e) {
      const int a = mesh.faces[f][e], b = mesh.faces[f][(e + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), static_cast<uint32_t>(f), e});
    }
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
    return std::tie(x.a, x.b, x.face) < std::tie(y.a, y.b, y.face);
  });
  auto normal = [&](size_t f) {
    return Vec3((mesh.corner(f, 1) - mesh.corner(f, 0)).cross(mesh.corner(f, 2) - mesh.corner(f, 0)));
  };
  auto uv_at = [&](size_t f, int vertex) {
    for (int c = 0; c < 3; ++c)
      if (mesh.faces[f][c] == vertex) return mesh.uvs[f][c];
    return Vec2(Vec2::Constant(std::nan("")));
  };
  for (size_t i = 0; i + 1 < edges.size(); ++i) {
    const Edge &x = edges[i], &y = edges[i + 1];
    if (x.a != y.a || x.b != y.b || (i + 2 < edges.size() && edges[i + 2].a == x.a && edges[i + 2].b == x.b))
      continue;  // not shared, or by more than two faces
    const Vec3 nx = normal(x.face), ny = normal(y.face);
    const bool coplanar = nx.dot(ny) >= (1 - 1e-9) * nx.norm() * ny.norm();
    const bool same_uvs =
        uv_at(x.face, x.a) == uv_at(y.face, x.a) && uv_at(x.face, x.b) == uv_at(y.face, x.b);
    if (coplanar && same_uvs) open[x.face] &= ~(1 << x.e), open[y.face] &= ~(1 << y.e);
  }
  return open;
}

MeshConnectivity mesh_connectivity(const TriangleMesh& mesh) {
  MeshConnectivity c;
  c.closed = is_closed(mesh);
  c.inside_out = c.closed && inward_wound(mesh);
  c.open = open_edges(mesh);
  return c;
}

}  // namespace splat
