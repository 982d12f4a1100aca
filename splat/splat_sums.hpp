#pragma once
/// The splatter's per-pixel sums and the adds of one splat into them (DESIGN section 5, step 4):
/// sum w c, sum w, sum w n, sum w d and the count of splats that contributed, where w is the
/// splat's kernel weight at the pixel times its scale, and the pixel passes the depth test.

#include <cstddef>
#include <cstdint>

#include "image.hpp"
#include "linalg.hpp"

namespace splat {

/// The sums of every pixel while splats come in, in the result's own arrays (row-major), so a
/// render holds one set of per-pixel buffers: color = sum w c, weight = sum w, normal = sum w n,
/// depth = sum w d until the splatter divides.
struct Sums {
  Rgba* wc;
  float* w;
  uint32_t* count;
  Vec3f* wn;
  float* wd;
  float* z;  ///< fuzzy: the depth of the surface kept; else null
  const float* visible;
  int width;
};

/// What one splat adds: its color and normal, and the depth test against the mesh's depth pass
/// (`visible`): a pixel with a depth d > 0 counts only if |d - v| <= tol v, or, where nothing
/// is seen (v not finite), unless `coverage`.
struct SplatAdd {
  float r, g, b, a;
  float nx, ny, nz;
  bool depth_test = false, coverage = false;
  float tol = 0;
};

/// Adds one pixel's w c, w, w n, w d and count: the definition, without the depth test (the
/// span's, or the fuzzy z-buffer's, decides first).
inline void add_pixel(const Sums& sums, size_t i, float w, float d, const SplatAdd& s) {
  Rgba& c = sums.wc[i];
  c.r += w * s.r, c.g += w * s.g, c.b += w * s.b, c.a += w * s.a;
  sums.w[i] += w;
  Vec3f& n = sums.wn[i];
  n.x() += w * s.nx, n.y() += w * s.ny, n.z() += w * s.nz;
  sums.wd[i] += w * d;
  ++sums.count[i];
}

/// Adds the n pixels from pixel index i on, with kernel weights weight[m] times scale and
/// depths depth[m] (0: none): in SSE2, four pixels a step. Each sum gets the scalar definition's
/// value bit for bit (add_span_scalar): a pixel with weight 0, or failing the depth test, adds
/// selected zeros, which change no sum (a sum starts at +0, and a round-to-nearest sum of
/// nonzero terms is never -0).
void add_span(const Sums& sums, size_t i, int n, const float* weight, const float* depth, float scale,
              const SplatAdd& s);

/// The definition, a pixel at a time.
void add_span_scalar(const Sums& sums, size_t i, int n, const float* weight, const float* depth, float scale,
                     const SplatAdd& s);

}  // namespace splat
