#pragma once
/// The splatter's first inner loop (docs/design.md section 5, step 4): the texture offsets
/// du = u(x) - u_k of pixel centers through a face's exact map, (s, t) / w with
/// (s, t, w) = R (x - x_k, 1). Where the CPU has AVX2 (picked at load), eight pixels a step;
/// elsewhere the portable loop, which GCC vectorizes for SSE2. Both do the same float
/// operations in the same order (no FMA), so the offsets are the same on every machine.

#include "core/base/cpu_dispatch.hpp"

namespace splat {

struct ExactMap {
  float rs[3], rt[3], rw[3];  ///< the rows of R, in the sample's level, about x_k, minus u_k
  float e2x = 0, e2y = 1;     ///< the clip's direction (texture space) ...
  float h2 = 0;               ///< ... and half width: |du . e2| <= h2 is kept (+inf: no clip)
  bool depth = false;         ///< w is the inverse depth
};

/// For m < n (a multiple of 8): ds[m], dt[m] the offset of the pixel at screen offset
/// (dx[m], dy[m]), or `far` where the ray misses the face's plane in front of the camera (w <= 0)
/// or the clip cuts it; depth[m] = 1 / w where w > 0 and the map has depth, else 0.
using ExactOffsetsFn = void (*)(const ExactMap&, const float*, const float*, int, float, float*, float*,
                                float*);
extern const CpuDispatch<ExactOffsetsFn> exact_offsets_builds;  ///< portable and AVX2
inline void exact_offsets(const ExactMap& map, const float* dx, const float* dy, int n, float far, float* ds,
                          float* dt, float* depth) {
  exact_offsets_builds.active()(map, dx, dy, n, far, ds, dt, depth);
}
void exact_offsets_portable(const ExactMap& map, const float* dx, const float* dy, int n, float far,
                            float* ds, float* dt, float* depth);

}  // namespace splat
