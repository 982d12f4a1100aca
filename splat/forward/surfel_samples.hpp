#pragma once
/// Surfels to splats (docs/points.md): a surfel is a disc on its tangent plane, and its splat is a
/// texel's, on that plane. With e1, e2 an orthonormal frame of the plane and h the surfel's
/// radius, the plane's coordinates u = ((p - c).e1, (p - c).e2) / h play the texel lattice's
/// part (a kernel as wide as the disc: estimate_radii's radius is the spacing to the 6th nearest
/// neighbour, so neighbouring kernels overlap): the kernel, the exact homography of the plane
/// (face_map), the Jacobian J = (D pi T)^-1 with T = h [e1 e2], the near-plane cut, the
/// normalization and the shading are the texels' own.
///
/// Visibility splatting (Pfister et al. 2000; Botsch et al. 2004's first pass): each front-facing
/// disc, |u| <= 1, writes its exact depth into the depth pass (the nearest at each
/// pixel, beside the meshes' own), and the splats then count within render.depth_tolerance of it:
/// the epsilon of the z-buffer is the tolerance, relative to the depth.

#include <vector>

#include "splat/forward/surface_samples.hpp"

namespace splat {

/// The nearest front-facing disc of every points object at each pixel center, into `depth`
/// (camera depth, +inf where none; kept where a mesh is nearer). One thread: a minimum is the
/// same in any order, and the pass is a small part of a render.
void surfel_depth_pass(const std::vector<SceneObject>& objects, const Camera& camera,
                       std::vector<float>& depth);

/// The splats of every points object, in order (objects, surfels), to `sink` in waves; their face
/// maps appended to `maps` before each wave; culls (behind the near plane, back-facing,
/// degenerate) and footprint caps counted in counts[object].
void stream_surfels(const std::vector<SceneObject>& objects, const Camera& camera,
                    const SampleOptions& options, std::vector<FaceMap>& maps,
                    std::vector<SampleCounts>& counts, const SampleSink& sink);

}  // namespace splat
