#pragma once
/// Boundary pixels of a rendered view (docs/design.md section 7), the seeds of the boundary band:
///  - coverage edges: a covered pixel 4-adjacent to an uncovered one (both are seeds);
///  - depth edges: 4-adjacent covered pixels p, q whose inverse depths 1/d jump by more than
///    kDepthEdgeRatio times the surface's own step on either side (p's other neighbour, q's other
///    neighbour), plus a floor of 1e-3 of 1/d. A plane's 1/d is affine in screen space (the third
///    row of M^-1, Eq. 1), so its steps are equal and never an edge however grazing; a smooth
///    curved surface changes its step slowly; an occlusion jumps.

#include <cstdint>
#include <vector>

namespace splat {

constexpr double kDepthEdgeRatio = 4.0;

/// covered and depth: w * h values (depth d > 0 where covered).
std::vector<uint8_t> boundary_pixels(const std::vector<uint8_t>& covered, const std::vector<float>& depth,
                                     int w, int h);

}  // namespace splat
