#pragma once
/// Surfels to splats (docs/points.md): a surfel is a disc on its tangent plane, and its splat is a
/// texel's, on that plane. With e1, e2 an orthonormal frame of the plane and h the surfel's
/// radius, the plane's coordinates u = ((p - c).e1, (p - c).e2) / h play the texel lattice's
/// part (a kernel as wide as the disc: estimate_radii's radius is the spacing to the 12th nearest
/// neighbour, so neighbouring kernels overlap): the kernel, the exact homography of the plane
/// (face_map), the Jacobian J = (D pi T)^-1 with T = h [e1 e2], the near-plane cut, the
/// normalization and the shading are the texels' own.
///
/// Visibility splatting (Pfister et al. 2000; Botsch et al. 2004's first pass): each front-facing
/// disc writes its exact depth (the ray-disc hit, mesh/raster/surfel_raster.hpp) into the depth pass
/// (PreparedScene), the nearest at each pixel beside the meshes' own, and the splats then count
/// within render.depth_tolerance of it: the z-buffer's epsilon is the tolerance, relative to depth.

#include <vector>

#include "splat/forward/surface_samples.hpp"

namespace splat {

/// The splats of every points object, in order (objects, the tree's roots depth first), to `sink`
/// in waves made on `threads` threads (the same for any count); their face maps appended to
/// `maps` before each wave and removed after it (`sink` must be done with a wave when it
/// returns, as the splatter is); culls (behind the near plane, back-facing, off screen, degenerate)
/// and footprint caps counted in counts[object].
void stream_surfels(const std::vector<SceneObject>& objects, const Camera& camera,
                    const SampleOptions& options, int threads, std::vector<FaceMap>& maps,
                    std::vector<SampleCounts>& counts, const SampleSink& sink);

}  // namespace splat
