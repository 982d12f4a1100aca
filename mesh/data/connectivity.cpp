#include "mesh/data/connectivity.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace splat {

namespace {

// One edge of a face, between welded vertices (welded_vertices: matched by position, so a UV
// seam, where a file splits its vertices, does not part the faces across it).
struct Edge {
  int a, b;  // welded vertex ids, a < b
  uint32_t face;
  uint8_t e;     // the face's edge: its corners e, e + 1
  bool forward;  // the face runs a -> b
};

// Every face's edges, sorted so the faces that share an edge are neighbours: the one edge list
// the mesh's connectivity is read from. (Not OpenMesh's half-edges: they cannot hold a face wound
// against its neighbour, which sheet_flips exists to find, nor an edge of three faces;
// docs/forward.md.) An edge of one place (a face with two corners at one point) is left out.
struct Edges {
  std::vector<int> id;  // welded_vertices
  std::vector<Edge> sorted;
};

Edges sorted_edges(const TriangleMesh& mesh) {
  Edges out;
  out.id = welded_vertices(mesh);
  const size_t n = mesh.face_count();
  out.sorted.reserve(3 * n);
  for (size_t f = 0; f < n; ++f)
    for (uint8_t e = 0; e < 3; ++e) {
      const int a = out.id[mesh.faces[f][e]], b = out.id[mesh.faces[f][(e + 1) % 3]];
      if (a != b) out.sorted.push_back({std::min(a, b), std::max(a, b), static_cast<uint32_t>(f), e, a < b});
    }
  std::sort(out.sorted.begin(), out.sorted.end(), [](const Edge& x, const Edge& y) {
    return std::tie(x.a, x.b, x.face) < std::tie(y.a, y.b, y.face);
  });
  return out;
}

// Calls pair(x, y) for every edge that exactly two faces share; returns whether every edge is
// shared by exactly two (and, since an edge of one place is left out, no face has two corners at
// one place): a closed surface.
template <class Pair>
bool for_each_shared_edge(const Edges& edges, size_t faces, Pair&& pair) {
  const std::vector<Edge>& s = edges.sorted;
  bool every_twice = !s.empty() && s.size() == 3 * faces;
  for (size_t i = 0; i < s.size();) {
    size_t j = i;
    while (j < s.size() && s[j].a == s[i].a && s[j].b == s[i].b) ++j;
    every_twice &= j - i == 2;
    if (j - i == 2 && s[i].face != s[i + 1].face) pair(s[i], s[i + 1]);
    i = j;
  }
  return every_twice;
}

std::vector<uint8_t> open_edges(const TriangleMesh& mesh, const Edges& edges) {
  const size_t n = mesh.face_count();
  std::vector<uint8_t> open(n, 7);
  if (!mesh.has_uvs()) return open;
  auto normal = [&](size_t f) {
    return Vec3((mesh.corner(f, 1) - mesh.corner(f, 0)).cross(mesh.corner(f, 2) - mesh.corner(f, 0)));
  };
  auto uv_at = [&](size_t f, int vertex) {
    for (int c = 0; c < 3; ++c)
      if (edges.id[mesh.faces[f][c]] == vertex) return mesh.uvs[f][c];
    return Vec2(Vec2::Constant(std::nan("")));
  };
  for_each_shared_edge(edges, n, [&](const Edge& x, const Edge& y) {
    const Vec3 nx = normal(x.face), ny = normal(y.face);
    const bool coplanar = nx.dot(ny) >= (1 - 1e-9) * nx.norm() * ny.norm();
    const bool same_uvs =
        uv_at(x.face, x.a) == uv_at(y.face, x.a) && uv_at(x.face, x.b) == uv_at(y.face, x.b);
    if (coplanar && same_uvs) open[x.face] &= ~(1 << x.e), open[y.face] &= ~(1 << y.e);
  });
  return open;
}

std::vector<uint8_t> sheet_flips(const TriangleMesh& mesh, const Edges& edges, bool* closed) {
  const size_t n = mesh.face_count();
  std::vector<uint8_t> flipped(n, 0);
  // The faces across each edge two faces share, as lists (CSR): a neighbour wound alike runs the
  // edge the other way, so one running it the same way has the other winding.
  struct Across {
    uint32_t face;
    bool opposed;  // wound against this face
  };
  std::vector<uint32_t> start(n + 1, 0);
  std::vector<std::pair<uint32_t, Across>> pairs;
  const bool every_twice = for_each_shared_edge(edges, n, [&](const Edge& x, const Edge& y) {
    const bool opposed = x.forward == y.forward;
    pairs.push_back({x.face, {y.face, opposed}});
    pairs.push_back({y.face, {x.face, opposed}});
  });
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

}  // namespace

std::vector<uint8_t> open_edges(const TriangleMesh& mesh) {
  return open_edges(mesh, sorted_edges(mesh));
}

std::vector<uint8_t> sheet_flips(const TriangleMesh& mesh, bool* closed) {
  return sheet_flips(mesh, sorted_edges(mesh), closed);
}

bool is_closed(const TriangleMesh& mesh) {
  bool closed = false;
  sheet_flips(mesh, &closed);
  return closed;
}

MeshConnectivity mesh_connectivity(const TriangleMesh& mesh) {
  MeshConnectivity c;
  const Edges edges = sorted_edges(mesh);  // one sort of the welded edges for all three
  c.flipped = sheet_flips(mesh, edges, &c.closed);
  c.inside_out = c.closed && inward_wound(mesh);
  c.open = open_edges(mesh, edges);
  return c;
}

}  // namespace splat
