#pragma once
/// The image formation of 3D Gaussian Splatting on the CPU (docs/gaussians.md), with splat's own
/// camera (pixel centres at +1/2, y down; camera space x right, y up, looking down -z):
///   each Gaussian's covariance S = R diag(s)^2 R^T, moved by its object's transform, projected
///   by the camera's Jacobian at its mean, S' = J W S W^T J^T, J's x / d and y / d clamped to 1.3
///   times the half field of view's tangent as 3DGS clamps them;
///   its colour from its spherical harmonics at the direction from the eye to its mean (in the
///   object's own frame), + 0.5, clamped at 0;
///   the screen-space filter (gaussian_filter.hpp);
///   sorted by depth (ties by index), composited front to back per pixel: alpha = min(0.99,
///   o G), skipped below 1/255, the pixel done before the Gaussian that would take its
///   transmittance below 1e-4; colour = sum c alpha T + T background (the scene's background,
///   linear as every colour of a scene file, sRGB-encoded into display values), alpha 1 - T;
///   a Gaussian reaches the pixels whose centres lie within r = ceil(3 sqrt(lambda_max)) of its
///   mean along x and y (lambda_max of the filtered S', floored as 3DGS floors it); analytic and
///   the ray model reach half a pixel and a pixel further (a pixel's square, a footprint's reach).
/// render.gaussian_model picks the image: the affine model's splat above (composite_affine.hpp,
/// in single-precision vectors; jacobian is compensated:variance=v on it), or the ray model's
/// integral along each pixel's ray (composite_rays.hpp), for every filter but analytic.
/// The composited values are display values, as 3DGS trains them: a PNG stores them as they are.
/// Tiles of 16 pixels, each its own work: the same bytes for any thread count.

#include "splat/scene/scene.hpp"
#include "splat/scene/scene_render.hpp"

namespace splat {

/// Renders a scene of Gaussian objects by `render.gaussian_filter`, or options.filter_spec when
/// it is given. stats: "filter", "gaussian_model", "gaussians" (read, culled, drawn; tile_lists: Gaussians
/// binned to tiles, summed over the tiles; pairs: Gaussian-pixel pairs evaluated), "seconds" (prepare: read,
/// project, sort; composite: bin and composite).
SceneRender render_gaussians(const Scene& scene, const SceneRenderOptions& options);

/// The reference of a Gaussian scene: the same Gaussians with no filter, each pixel the mean of
/// n x n samples at its strata's centres, each sample composited as a pixel is.
SceneRender reference_gaussians(const Scene& scene, int n, int threads, const PixelWindow& window);

}  // namespace splat
