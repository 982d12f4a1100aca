#pragma once
/// The forward splatter (DESIGN section 5, steps 3-5). Each splat k, at screen position x_k with
/// Jacobian J_k = du/dx there, adds w_k(x) = rho(J_k (x - x_k); J_k) to every pixel of the screen
/// bounding box of its support: sum w c, sum w, sum w n, and a count. rho is the registry's
/// texture-space kernel, normalized to integrate to 1 over texture space, so inside a surface
/// the weights of the texel lattice sum to about 1 at every pixel (EWA splatting's 1/|J^-1|).
/// Splats are binned into screen tiles; each tile accumulates its splats in their global order,
/// so the result is bitwise identical for any thread count.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "filter.hpp"
#include "image.hpp"

namespace splat {

struct Splat {
  float x, y;                ///< screen position, pixels
  float j11, j12, j21, j22;  ///< J = du/dx, texels per pixel
  Rgba color;
  float nx, ny, nz;  ///< world normal of the sample
  int32_t face;      ///< index into the depth planes, -1: no depth test
};

/// 1/d is affine in (x, y, 1) on a planar face: inverse_depth = a . (x, y, 1).
struct DepthPlane {
  float a, b, c;
};

enum class Visibility { mesh_depth, fuzzy, none };
enum class Normalization { normalize, none, alpha };

struct SplatOptions {
  Visibility visibility = Visibility::mesh_depth;
  Normalization normalization = Normalization::normalize;
  double depth_tolerance = 0.02;  ///< relative: |d_splat - d_visible| <= tol d_visible
  float min_weight = 1e-3f;       ///< |sum w| below this is not divided by (guarded)
  int threads = 0;
};

struct SplatResult {
  Image color;                        ///< per the normalization policy; alpha = coverage
  std::vector<float> weight;          ///< sum w
  std::vector<uint32_t> count;        ///< splats that contributed
  std::vector<Vec3> normal;           ///< normalized sum w n (0 where nothing landed)
  std::vector<uint8_t> guarded_mask;  ///< 1 where splats landed but |sum w| was too small to divide
  uint64_t kernel_evaluations = 0, guarded = 0, out_of_view = 0;
};

/// `visible_depth` (the mesh's depth pass, +inf where nothing is seen) is used by mesh-depth.
SplatResult splat_all(const Filter& kernel_filter, const std::vector<Splat>& splats,
                      const std::vector<DepthPlane>& planes, const std::vector<float>& visible_depth,
                      int width, int height, const Rgba& background, const SplatOptions& options);

/// True if the filter is one of the splattable kernels (tag "forward").
bool is_splattable(const Filter& filter);

/// The filter's max_footprint (texels per pixel along the widest axis): forward mapping clamps
/// J to it (clamp_footprint), as backward mapping moves to a pyramid level.
double splat_max_footprint(const Filter& filter);

}  // namespace splat
