#pragma GCC diagnostic ignored "-Wpsabi"  // 4-lane double vectors pass only within the AVX2 build
#include "splat/gaussians/project_gaussians.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <Eigen/Eigenvalues>

#include "core/base/cpu_dispatch.hpp"

namespace splat {

namespace {

// W lanes of doubles, GCC's vector extension: 2 (an SSE2 register, every x86-64 machine) or 4
// (AVX2). Each lane's operations are the same either way, so the two builds give the same bytes.
template <int W>
struct DoubleLanes;
template <>
struct DoubleLanes<2> {
  using V = double __attribute__((vector_size(16)));
};
template <>
struct DoubleLanes<4> {
  using V = double __attribute__((vector_size(32)));
};

// What the lanes give each Gaussian: the rest (the filter, the reach, the cull) is per Gaussian.
struct LaneResult {
  double depth, x, y;       // depth d = -Z, screen position
  double s11, s12, s22;     // S' = J W S W^T J^T
  double opacity;           // with Mip-Splatting's 3D filter's mass kept
  double mean[3], cov3[6];  // world mean, S in the world (xx, xy, xz, yy, yz, zz)
  float color[3];
};

template <int W>
[[gnu::always_inline]] inline typename DoubleLanes<W>::V sqrt_lanes(typename DoubleLanes<W>::V x) {
  typename DoubleLanes<W>::V r;
  for (int l = 0; l < W; ++l) r[l] = std::sqrt(x[l]);
  return r;
}

// S v for a symmetric S given as (xx, xy, xz, yy, yz, zz).
template <class V>
[[gnu::always_inline]] inline void times_symmetric(const V (&m)[6], const V (&v)[3], V (&o)[3]) {
  o[0] = m[0] * v[0] + m[1] * v[1] + m[2] * v[2];
  o[1] = m[1] * v[0] + m[3] * v[1] + m[4] * v[2];
  o[2] = m[2] * v[0] + m[4] * v[1] + m[5] * v[2];
}

// Gaussians idx[0..W) through the projection and the harmonics, into out[0..W).
template <int W>
[[gnu::always_inline]] inline void project_lanes(const GaussianCloud& g, const ProjectionFrame& f,
                                                 const size_t (&idx)[W], LaneResult* out) {
  using V = typename DoubleLanes<W>::V;
  // The lanes' inputs, gathered by Gaussian: position, scale, quaternion, opacity, 3D filter.
  double in[12][W] = {};
  const bool filter_3d = f.filter.filter_3d && !g.filter_3d.empty();
  for (int l = 0; l < W; ++l) {
    const size_t i = idx[l];
    for (int a = 0; a < 3; ++a) in[a][l] = g.position[i][a], in[3 + a][l] = g.scale[i][a];
    for (int a = 0; a < 4; ++a) in[6 + a][l] = g.rotation[i][a];
    in[10][l] = g.opacity[i];
    in[11][l] = filter_3d ? g.filter_3d[i] : 0;
  }
  V v[12];
  std::memcpy(v, in, sizeof v);
  const V p[3] = {v[0], v[1], v[2]}, s[3] = {v[3], v[4], v[5]}, q[4] = {v[6], v[7], v[8], v[9]};
  V opacity = v[10];
  const V f3d = v[11];
  const Mat3 &rt = f.object_rotation, &rc = f.camera_rotation;
  const double scale = f.object_scale, size = std::abs(scale), sign = scale < 0 ? -1 : 1;
  // The world mean R (s x) + t, and x - eye.
  V mean[3], e[3];
  for (int a = 0; a < 3; ++a) {
    mean[a] =
        rt(a, 0) * (p[0] * scale) + rt(a, 1) * (p[1] * scale) + rt(a, 2) * (p[2] * scale) + f.translate[a];
    e[a] = mean[a] - f.eye[a];
  }
  // Camera space, d = -Z.
  V t[3];
  for (int a = 0; a < 3; ++a) t[a] = rc(a, 0) * e[0] + rc(a, 1) * e[1] + rc(a, 2) * e[2];
  const V d = -t[2];
  // The rotation R = R_object R(q), q = (w, x, y, z) a unit quaternion.
  const V w = q[0], x = q[1], y = q[2], z = q[3];
  const V m[3][3] = {{1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)},
                     {2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x)},
                     {2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)}};
  V r[3][3];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) r[a][b] = rt(a, 0) * m[0][b] + rt(a, 1) * m[1][b] + rt(a, 2) * m[2][b];
  // The variances, grown by Mip-Splatting's 3D filter with the opacity times sqrt(det S / det S+)
  // (its get_scaling_with_3D_filter, get_opacity_with_3D_filter).
  V s2[3];
  for (int a = 0; a < 3; ++a) s2[a] = (s[a] * size) * (s[a] * size);
  if (filter_3d) {
    const V h = f3d * size, h2 = h * h;
    const V grown[3] = {s2[0] + h2, s2[1] + h2, s2[2] + h2};
    opacity = opacity * sqrt_lanes<W>((s2[0] * s2[1] * s2[2]) / (grown[0] * grown[1] * grown[2]));
    for (int a = 0; a < 3; ++a) s2[a] = grown[a];
  }
  // S = R diag(s2) R^T.
  constexpr int kPairs[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
  V cov3[6];
  for (int k = 0; k < 6; ++k) {
    const int a = kPairs[k][0], b = kPairs[k][1];
    cov3[k] = r[a][0] * r[b][0] * s2[0] + r[a][1] * r[b][1] * s2[1] + r[a][2] * r[b][2] * s2[2];
  }
  // J at the mean, its X / d and Y / d clamped to 1.3 times the half field of view's tangent
  // (3DGS's), times the camera's rotation W: the rows of J W.
  const double lim_x = 1.3 * 0.5 * f.width / f.fx, lim_y = 1.3 * 0.5 * f.height / f.fy;
  V ux = t[0] / d, uy = t[1] / d;
  ux = ux < -lim_x ? V{} - lim_x : ux > lim_x ? V{} + lim_x : ux;
  uy = uy < -lim_y ? V{} - lim_y : uy > lim_y ? V{} + lim_y : uy;
  const V tx = ux * d, ty = uy * d;
  const V j00 = f.fx / d, j02 = f.fx * tx / (d * d), j11 = -f.fy / d, j12 = -f.fy * ty / (d * d);
  V jw0[3], jw1[3];
  for (int c = 0; c < 3; ++c)
    jw0[c] = j00 * rc(0, c) + j02 * rc(2, c), jw1[c] = j11 * rc(1, c) + j12 * rc(2, c);
  // S' = (J W) S (J W)^T: S times each row, then the rows' products.
  V c0[3], c1[3];
  times_symmetric<V>(cov3, jw0, c0), times_symmetric<V>(cov3, jw1, c1);
  const V s11 = jw0[0] * c0[0] + jw0[1] * c0[1] + jw0[2] * c0[2];
  const V s12 = jw0[0] * c1[0] + jw0[1] * c1[1] + jw0[2] * c1[2];
  const V s22 = jw1[0] * c1[0] + jw1[1] * c1[1] + jw1[2] * c1[2];
  const V sx = f.cx + f.fx * t[0] / d, sy = f.cy - f.fy * t[1] / d;
  // The colour: real spherical harmonics of degree 0 to 3 (3DGS's constants and signs) at the
  // direction from the eye to the mean, in the object's frame (a negative scale mirrors it).
  const V length = sqrt_lanes<W>(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
  V dir[3];
  const V u[3] = {e[0] / length, e[1] / length, e[2] / length};
  for (int a = 0; a < 3; ++a) dir[a] = sign * (rt(0, a) * u[0] + rt(1, a) * u[1] + rt(2, a) * u[2]);
  const int degree = g.sh_degree, coefficients = g.coefficients();
  V basis[16];
  basis[0] = V{} + kShC0;
  if (degree > 0) {
    constexpr double C1 = 0.4886025119029199;
    basis[1] = -C1 * dir[1], basis[2] = C1 * dir[2], basis[3] = -C1 * dir[0];
  }
  if (degree > 1) {
    const V xx = dir[0] * dir[0], yy = dir[1] * dir[1], zz = dir[2] * dir[2];
    const V &dx = dir[0], &dy = dir[1], &dz = dir[2];
    basis[4] = 1.0925484305920792 * dx * dy, basis[5] = -1.0925484305920792 * dy * dz;
    basis[6] = 0.31539156525252005 * (2.0 * zz - xx - yy), basis[7] = -1.0925484305920792 * dx * dz;
    basis[8] = 0.5462742152960396 * (xx - yy);
    if (degree > 2) {
      basis[9] = -0.5900435899266435 * dy * (3.0 * xx - yy), basis[10] = 2.890611442640554 * dx * dy * dz;
      basis[11] = -0.4570457994644658 * dy * (4.0 * zz - xx - yy);
      basis[12] = 0.3731763325901154 * dz * (2.0 * zz - 3.0 * xx - 3.0 * yy);
      basis[13] = -0.4570457994644658 * dx * (4.0 * zz - xx - yy),
      basis[14] = 1.445305721320277 * dz * (xx - yy);
      basis[15] = -0.5900435899266435 * dx * (xx - 3.0 * yy);
    }
  }
  V color[3] = {};
  for (int j = 0; j < coefficients; ++j)
    for (int ch = 0; ch < 3; ++ch) {
      double c[W];
      for (int l = 0; l < W; ++l) c[l] = g.sh[(idx[l] * coefficients + j) * 3 + ch];
      V coefficient;
      std::memcpy(&coefficient, c, sizeof coefficient);
      color[ch] = color[ch] + basis[j] * coefficient;
    }
  for (int l = 0; l < W; ++l) {
    LaneResult& o = out[l];
    o.depth = d[l], o.x = sx[l], o.y = sy[l], o.s11 = s11[l], o.s12 = s12[l], o.s22 = s22[l];
    o.opacity = opacity[l];
    for (int a = 0; a < 3; ++a) o.mean[a] = mean[a][l];
    for (int k = 0; k < 6; ++k) o.cov3[k] = cov3[k][l];
    for (int ch = 0; ch < 3; ++ch) o.color[ch] = static_cast<float>(std::max(color[ch][l] + 0.5, 0.0));
  }
}

// The rest of one Gaussian, after its lanes: the near plane, the filter, the pixels it reaches.
[[gnu::noinline]] bool finish(const LaneResult& o, const ProjectionFrame& f, Projected& q,
                              WorldGaussian* world) {
  if (!(o.depth > f.near)) return false;
  const GaussianFilter& filter = f.filter;
  q.mean = Vec2(o.x, o.y);
  q.depth = o.depth;
  q.cov << o.s11, o.s12, o.s12, o.s22;
  q.opacity = o.opacity;
  double reach = 0;
  if (filter.kind == GaussianFilterKind::analytic) {
    const Eigen::SelfAdjointEigenSolver<Mat2> e(q.cov);
    q.axes = e.eigenvectors();
    q.sigma = e.eigenvalues().cwiseMax(0).cwiseSqrt();
    reach = radius_of(q.cov) + 0.5;
  } else {
    const double v = filter.kind == GaussianFilterKind::none ? 0 : filter.variance;
    const Mat2 filtered = q.cov + v * Mat2::Identity();
    const double det = filtered.determinant();
    if (!(det > 0)) return false;
    q.conic = filtered.inverse();
    // The affine model's compensation (jacobian's too: on it the pixel's preimage carried back
    // through the one Jacobian at the mean is v I again, docs/gaussians.md); the ray compositor
    // compensates per ray.
    if (filter.compensate && !f.rays) q.opacity *= std::sqrt(std::max(0.0, q.cov.determinant()) / det);
    reach = radius_of(filtered) + (f.rays ? 1 : 0);
  }
  q.x0 = static_cast<int>(std::ceil(q.mean.x() - reach - 0.5));
  q.x1 = static_cast<int>(std::floor(q.mean.x() + reach - 0.5)) + 1;
  q.y0 = static_cast<int>(std::ceil(q.mean.y() - reach - 0.5));
  q.y1 = static_cast<int>(std::floor(q.mean.y() + reach - 0.5)) + 1;
  if (q.x1 <= 0 || q.y1 <= 0 || q.x0 >= f.width || q.y0 >= f.height) return false;
  q.color = Vec3f(o.color[0], o.color[1], o.color[2]);
  if (world) {
    Mat3 cov;
    cov << o.cov3[0], o.cov3[1], o.cov3[2], o.cov3[1], o.cov3[3], o.cov3[4], o.cov3[2], o.cov3[4], o.cov3[5];
    *world = {Vec3(o.mean[0], o.mean[1], o.mean[2]), cov, -std::log(255 * q.opacity) - 1e-9};
  }
  return true;
}

template <int W>
[[gnu::always_inline]] inline void project_range(const GaussianCloud& g, const ProjectionFrame& f,
                                                 size_t begin, size_t end, Projected* slots,
                                                 WorldGaussian* world, uint8_t* kept) {
  LaneResult out[W];
  for (size_t i0 = begin; i0 < end; i0 += W) {
    // A last batch short of W repeats its last Gaussian in the lanes past the end.
    const size_t n = std::min<size_t>(W, end - i0);
    size_t idx[W];
    for (int l = 0; l < W; ++l) idx[l] = i0 + std::min<size_t>(l, n - 1);
    project_lanes<W>(g, f, idx, out);
    for (size_t l = 0; l < n; ++l)
      kept[i0 + l] = finish(out[l], f, slots[i0 + l], world ? world + i0 + l : nullptr);
  }
}

void project_portable(const GaussianCloud& g, const ProjectionFrame& f, size_t begin, size_t end,
                      Projected* slots, WorldGaussian* world, uint8_t* kept) {
  project_range<2>(g, f, begin, end, slots, world, kept);
}

#if defined(__x86_64__)
__attribute__((target("avx2"))) void project_avx2(const GaussianCloud& g, const ProjectionFrame& f,
                                                  size_t begin, size_t end, Projected* slots,
                                                  WorldGaussian* world, uint8_t* kept) {
  project_range<4>(g, f, begin, end, slots, world, kept);
}
#endif

}  // namespace

#if defined(__x86_64__)
const CpuDispatch<ProjectGaussiansFn> project_gaussians_builds(project_portable, Isa::avx2, project_avx2);
#else
const CpuDispatch<ProjectGaussiansFn> project_gaussians_builds(project_portable, Isa::portable,
                                                               project_portable);
#endif

double radius_of(const Mat2& c) {
  const double mid = 0.5 * (c(0, 0) + c(1, 1)), det = c.determinant();
  return std::ceil(3 * std::sqrt(mid + std::sqrt(std::max(0.1, mid * mid - det))));
}

void project_gaussians(const GaussianCloud& g, const ProjectionFrame& frame, size_t begin, size_t end,
                       Projected* slots, WorldGaussian* world, uint8_t* kept) {
  project_gaussians_builds.active()(g, frame, begin, end, slots, world, kept);
}

}  // namespace splat
