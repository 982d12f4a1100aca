#pragma once
/// Forward image warping (Chen et al. 1999; docs/design.md section 5 in 2D): every input pixel k, at
/// u_k = (i + 1/2, j + 1/2), is splatted at x_k = H^-1 u_k with the Jacobian J_k = du/dx of H
/// there, through the same kernels and normalization as the mesh renderer. Pixels of the input
/// whose image lies on or beyond the horizon (w <= 0 under H^-1) are dropped and counted.

#include "core/geometry/homography.hpp"
#include "core/texture/texture.hpp"
#include "splat/forward/splatter.hpp"

namespace splat {

struct ForwardWarpResult {
  SplatResult splats;
  uint64_t samples = 0, beyond_horizon = 0;
};

ForwardWarpResult forward_warp(const Texture& texture, const Homography& h, const Filter& kernel, int width,
                               int height, const SplatOptions& options);

}  // namespace splat
