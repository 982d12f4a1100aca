#pragma once
/// The edges of a mesh's faces that bound the magnified levels' band (docs/forward.md, "Every
/// scale"). Internal to the surface sampling.

#include <cstdint>
#include <vector>

#include "mesh/triangle_mesh.hpp"

namespace splat::sampling {

// Per face, which of its edges (bit e: corners e, e + 1) bound a band of the magnified levels
// (FaceSampler::raw_level): all but an edge shared with a coplanar face that has the same UVs at
// both its corners, across which the texel lattice and the face map run on unchanged (the
// diagonal of a quad). By sorting the edges, as is_closed does.
std::vector<uint8_t> open_edges(const TriangleMesh& mesh);

}  // namespace splat::sampling
