#pragma once
/// The compositor of the ray model (render.gaussian_model `ray`, docs/gaussians.md): each pixel
/// follows its own ray, the Gaussian's response there its ray integral's marginal across the
/// ray, at the miss vector, with the pixel's preimage convolved in (render_gaussians.hpp). What a
/// ray gives every Gaussian is computed once a pixel (PixelRay); a tile takes its Gaussians front
/// to back over its pixels in double-precision vectors (2 lanes in SSE2, 4 in AVX2, the same lane
/// operations), the exp by exp_by_polynomial in double, stopping where every pixel is done.
/// Internal to render_gaussians.cpp.

#include <cstdint>
#include <vector>

#include "core/geometry/pixel_window.hpp"
#include "core/image/image.hpp"
#include "mesh/camera/camera.hpp"

namespace splat {

/// What a pixel's ray gives every Gaussian's response, computed once a pixel: the ray r from the
/// eye, a basis (e1, e2) of the plane across it, the products of the basis' components that turn
/// S into its marginal C = B^T S B (C_ab = a sum over S's six entries), and M1 = A1^-1 A1^-T with
/// A1 the projection's Jacobian in that plane at the ray's point at unit distance: at distance t
/// the Jacobian is A1 / t (every entry of the perspective's Jacobian goes as 1 / depth), so the
/// pixel's preimage v A^-1 A^-T is v t^2 M1.
struct PixelRay {
  Vec3 r, e1, e2;
  double c11[6], c12[6], c22[6];  ///< over (S00, S11, S22, S01, S02, S12)
  Mat2 m1;
};
PixelRay pixel_ray(const Camera& camera, const Vec2& x);

/// One Gaussian as the ray compositor needs it, in compositing order.
struct RayGaussian {
  Vec3 to_mean;        ///< its mean less the eye, world
  double s6[6];        ///< its covariance S: S00, S11, S22, S01, S02, S12
  double opacity;      ///< o
  double least_power;  ///< ln(1 / (255 o)): below it o exp(power) < 1/255
  float r, g, b;       ///< its colour
  float depth;         ///< of its mean
  int x0, y0, x1, y1;  ///< the pixels [x0, x1) x [y0, y1) of its square
};

/// Where a Gaussian's response on the ray model can reach 1/255, the pixels whose rays
/// may take a part of it: o sqrt(det C / det F) exp(-m^T F^-1 m / 2) >= 1/255 needs m^T F^-1 m
/// <= k^2 = 2 ln(255 o), with F = C + v t^2 M1 the ray's marginal grown by the pixel's preimage.
/// M1's largest eigenvalue is at most 1 / min(fx, fy)^2 (the pinhole's Jacobian at unit distance
/// stretches the plane across a ray at least f times) and t at most |mean - eye|, so F <= C + s I
/// with s = v |mean - eye|^2 / min(fx, fy)^2, the marginal of S + s I; and m^T (C + s I)^-1 m is
/// the least Mahalanobis distance along the ray under S + s I. So the pixels are those whose rays
/// meet the ellipsoid of S + s I at radius k: its image, the ellipse whose dual conic is
/// K R (m m^T - k^2 (S + s I)) R^T K^T (m = mean - eye), exact where the ellipsoid lies wholly in
/// front of the eye's plane; else none is known and the square alone bounds it.
struct RayReach {
  bool ellipse = false;
  double cx = 0, cy = 0;          ///< its centre, pixels
  double qa = 0, qb = 0, qc = 0;  ///< qa dx^2 + qb dx dy + qc dy^2 <= 1 inside, (dx, dy) from the centre
};
RayReach ray_reach(const RayGaussian& g, const Camera& camera, double variance);

struct RayComposite {
  Image color;               ///< colour + T background, alpha 1 - T (display values)
  std::vector<float> depth;  ///< the depth of the first Gaussian that contributed, else +inf
  uint64_t pairs = 0;        ///< Gaussian-pixel pairs evaluated (those inside its square)
  uint64_t tile_lists = 0;   ///< Gaussians binned to tiles, summed over the tiles
};

/// How the rays take the Gaussians: the pixel's preimage's variance v (px^2; 0: none), whether
/// the opacity keeps the mass (times sqrt(det C / det F), jacobian and the compensated filters)
/// or is left alone (dilate), and where in its pixel each ray passes, from the centre (a
/// reference's stratum: the offset, in pixels).
struct RayOptions {
  double variance = 1.0 / 12;
  bool compensate = true;
  Vec2 offset = Vec2::Zero();
};

/// The image of `gaussians` under the options (a box pixel's 1/12, compensated) over the pixels
/// of `window` (the whole image if empty) on `background`, an image of the window's size,
/// tile-parallel: the same bytes for any
/// thread count. Unless `quiet`, a progress line on a terminal.
RayComposite composite_rays(const std::vector<RayGaussian>& gaussians, const Camera& camera,
                            const RayOptions& options, const PixelWindow& window, const float background[3],
                            int threads, bool quiet);

}  // namespace splat
