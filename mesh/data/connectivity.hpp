#pragma once
/// What the forward sampler needs of a mesh's connectivity, made once with its objects
/// (splat/scene/scene_objects.hpp) and kept with them: whether it is closed, whether it is wound
/// inward, and which edges of each face bound the magnified levels' band.

#include <cstdint>
#include <vector>

#include "mesh/data/triangle_mesh.hpp"

namespace splat {

// Per face, which of its edges (bit e: corners e, e + 1) bound a band of the magnified levels
// (docs/forward.md, "Every scale"): all but an edge shared with a coplanar face that has the same
// UVs at both its corners, across which the texel lattice and the face map run on unchanged (the
// diagonal of a quad). Edges are matched by their corners' positions, as is_closed matches them.
std::vector<uint8_t> open_edges(const TriangleMesh& mesh);

// Per face, 1 where its winding runs against its sheet's. A sheet is the faces joined across
// edges that exactly two of them share (matched by position, as is_closed matches them), each
// sheet oriented as most of its area is wound. With it a face's side towards the eye is the
// sheet's side, not an accident of one face's winding (a face flipped by an exporter): the
// forward depth test keeps a sheet's back from showing through its front (sees_back).
// With `closed`, also whether the mesh is closed (is_closed), from the same edges.
std::vector<uint8_t> sheet_flips(const TriangleMesh& mesh, bool* closed = nullptr);

/// True if every edge, matched by its corners' positions (so UV seams, where vertices are split,
/// do not open it), is shared by exactly two faces: a closed surface, whose back faces are never
/// seen from outside it.
bool is_closed(const TriangleMesh& mesh);

struct MeshConnectivity {
  bool closed = false;           ///< is_closed
  bool inside_out = false;       ///< closed and inward_wound
  std::vector<uint8_t> open;     ///< open_edges, one entry a face
  std::vector<uint8_t> flipped;  ///< sheet_flips, one entry a face
};

/// All of the above from one sort of the mesh's edges.
MeshConnectivity mesh_connectivity(const TriangleMesh& mesh);

}  // namespace splat
