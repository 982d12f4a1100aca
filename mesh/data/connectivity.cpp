#include "mesh/data/connectivity.hpp"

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

std::vector<uint8_t> sheet_flips(const TriangleMesh& mesh, bool* closed) {
  const size_t n = mesh.face_count();
  std::vector<uint8_t> flipped(n, 0);
  const std::vector<int> id = welded_vertices(mesh);
  struct Edge {
    int a, b;  // welded vertex ids, a < b
    uint32_t face;
    bool forward;  // the face runs a -> b
  };
  std::vector<Edge> edges;
  edges.reserve(3 * n);
  for (size_t f = 0; f < n; ++f)
    for (int e = 0; e < 3; ++e) {
      const int a = id[mesh.faces[f][e]], b = id[mesh.faces[f][(e + 1) % 3]];
      if (a != b) edges.push_back({std::min(a, b), std::max(a, b), static_cast<uint32_t>(f), a < b});
    }
  // Closed: every edge shared by exactly two faces, and no face with two corners at one place.
  bool every_twice = !edges.empty() && edges.size() == 3 * n;
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
    return std::tie(x.a, x.b, x.face) < std::tie(y.a, y.b, y.face);
  });
  // The faces across each edge two faces share, as lists (CSR): a neighbour wound alike runs the
  // edge the other way, so one running it the same way has the other winding.
  struct Across {
    uint32_t face;
    bool opposed;  // wound against this face
  };
  std::vector<uint32_t> start(n + 1, 0);
  std::vector<std::pair<uint32_t, Across>> pairs;
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j].a == edges[i].a && edges[j].b == edges[i].b) ++j;
    every_twice &= j - i == 2;
    if (j - i == 2 && edges[i].face != edges[i + 1].face) {
      const bool opposed = edges[i].forward == edges[i + 1].forward;
      pairs.push_back({edges[i].face, {edges[i + 1].face, opposed}});
      pairs.push_back({edges[i + 1].face, {edges[i].face, opposed}});
    }
    i = j;
  }
  for (const auto& p : pairs) ++start[p.first + 1];
  for (size_t f = 0; f < n; ++f) start[f + 1] += start[f];
  std::vector<Across> across(pairs.size());
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (const auto& p : pairs) across[fill[p.first]++] = p.second;
  // Each sheet from its first face, breadth first; then turned whole if most of its area was
  // flipped, so a sheet takes the winding of most of it, and a consistently wound mesh keeps its
  // own. Where a sheet cannot be oriented (a Moebius strip) the first winding reached stays.
  std::vector<uint8_t> seen(n, 0);
  std::vector<uint32_t> sheet;
  for (size_t f0 = 0; f0 < n; ++f0) {
    if (seen[f0]) continue;
    sheet.assign(1, static_cast<uint32_t>(f0));
    seen[f0] = 1;
    double area[2] = {0, 0};
    for (size_t k = 0; k < sheet.size(); ++k) {
      const uint32_t f = sheet[k];
      area[flipped[f]] +=
          (mesh.corner(f, 1) - mesh.corner(f, 0)).cross(mesh.corner(f, 2) - mesh.corner(f, 0)).norm();
      for (uint32_t i = start[f]; i < start[f + 1]; ++i) {
        const Across& g = across[i];
        if (seen[g.face]) continue;
        seen[g.face] = 1;
        flipped[g.face] = flipped[f] ^ static_cast<uint8_t>(g.opposed);
        sheet.push_back(g.face);
      }
    }
    if (area[1] > area[0])
      for (const uint32_t f : sheet) flipped[f] ^= 1;
  }
  if (closed) *closed = every_twice;
  return flipped;
}

bool is_closed(const TriangleMesh& mesh) {
  bool closed = false;
  sheet_flips(mesh, &closed);
  return closed;
}

MeshConnectivity mesh_connectivity(const TriangleMesh& mesh) {
  MeshConnectivity c;
  c.flipped = sheet_flips(mesh, &c.closed);  // one sort of the welded edges for both
  c.inside_out = c.closed && inward_wound(mesh);
  c.open = open_edges(mesh);
  return c;
}

}  // namespace splat
