#include "splat/gaussians/composite_rays.hpp"

#pragma GCC diagnostic ignored "-Wpsabi"  // 4-lane double vectors pass only within the AVX2 build

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <tbb/parallel_for.h>

#include "core/base/cpu_dispatch.hpp"
#include "core/base/parallel.hpp"
#include "core/base/progress.hpp"
#include "splat/gaussians/composite_affine.hpp"
#include "splat/gaussians/tile_lists.hpp"

namespace splat {

PixelRay pixel_ray(const Camera& cam, const Vec2& x) {
  PixelRay ray;
  const Vec3 ray_cam((x.x() - cam.cx()) / cam.focal_x(), -(x.y() - cam.cy()) / cam.focal(), -1);
  ray.r = (cam.rotation().transpose() * ray_cam).normalized();
  const Vec3 axis = std::abs(ray.r.x()) < 0.6 ? Vec3::UnitX() : Vec3::UnitY();
  ray.e1 = ray.r.cross(axis).normalized(), ray.e2 = ray.r.cross(ray.e1);
  auto products = [](const Vec3& a, const Vec3& b, double* c) {
    c[0] = a.x() * b.x(), c[1] = a.y() * b.y(), c[2] = a.z() * b.z();
    c[3] = a.x() * b.y() + a.y() * b.x(), c[4] = a.x() * b.z() + a.z() * b.x(),
    c[5] = a.y() * b.z() + a.z() * b.y();
  };
  products(ray.e1, ray.e1, ray.c11), products(ray.e1, ray.e2, ray.c12), products(ray.e2, ray.e2, ray.c22);
  Eigen::Matrix<double, 3, 2> basis;
  basis << ray.e1, ray.e2;
  const Mat2 a1 = cam.projection_jacobian(cam.spec().eye + ray.r) * basis;
  const Mat2 a1_inv = a1.inverse();
  ray.m1 = a1_inv * a1_inv.transpose();
  return ray;
}

RayReach ray_reach(const RayGaussian& g, const Camera& camera, double variance) {
  RayReach r;
  const double k2 = -2 * g.least_power;
  if (!(k2 > 0)) return r;
  const double f = std::min(camera.focal_x(), camera.focal());
  const double s = variance * g.to_mean.squaredNorm() / (f * f);
  Mat3 grown;
  grown << g.s6[0] + s, g.s6[3], g.s6[4], g.s6[3], g.s6[1] + s, g.s6[5], g.s6[4], g.s6[5], g.s6[2] + s;
  grown *= k2 * (1 + 1e-6);  // a margin over rounding: a tile of the exact reach is never dropped
  const Mat3 kr = camera.k() * camera.rotation();
  const Vec3 h = kr * g.to_mean;
  const Mat3 d = h * h.transpose() - kr * grown * kr.transpose();
  // d_33 = depth^2 - the ellipsoid's variance along the view axis: positive with a margin where
  // it lies wholly in front of the eye's plane, so that its image is bounded.
  if (!(h.z() > 0 && d(2, 2) > 1e-6 * h.z() * h.z())) return r;
  r.cx = d(0, 2) / d(2, 2), r.cy = d(1, 2) / d(2, 2);
  Mat2 shape;  // the ellipse (x - c)^T shape^-1 (x - c) <= 1
  shape << -d(0, 0) / d(2, 2) + r.cx * r.cx, -d(0, 1) / d(2, 2) + r.cx * r.cy,
      -d(1, 0) / d(2, 2) + r.cy * r.cx, -d(1, 1) / d(2, 2) + r.cy * r.cy;
  const double det = shape.determinant();
  if (!(shape(0, 0) > 0 && det > 0) || !std::isfinite(det)) return r;
  r.qa = shape(1, 1) / det, r.qb = -2 * shape(0, 1) / det, r.qc = shape(0, 0) / det;
  r.ellipse = std::isfinite(r.cx) && std::isfinite(r.cy) && r.qa > 0 && r.qc > 0;
  return r;
}

namespace {

constexpr int kTile = kGaussianTile;

// The pixels [xa, xb) of row y whose rays' points (their centres moved by `offset`) the reach's
// ellipse holds (all of [xa, xb) where it is none), with a margin over rounding.
inline void reach_span(const RayReach& r, const Vec2& offset, int y, int& xa, int& xb) {
  if (!r.ellipse) return;
  const double dy = y + 0.5 + offset.y() - r.cy, most = 1 + 1e-6;
  const double disc = r.qb * r.qb * dy * dy - 4 * r.qa * (r.qc * dy * dy - most);
  if (!(disc >= 0)) {
    xb = xa;
    return;
  }
  const double root = std::sqrt(disc), lo = (-r.qb * dy - root) / (2 * r.qa),
               hi = (-r.qb * dy + root) / (2 * r.qa);
  // centres x + 0.5 in [cx + lo, cx + hi], a thousandth of a pixel to spare
  xa = std::max(xa, static_cast<int>(std::ceil(r.cx + lo - 0.5 - offset.x() - 1e-3)));
  xb = std::min(xb, static_cast<int>(std::floor(r.cx + hi - 0.5 - offset.x() + 1e-3)) + 1);
}
constexpr int kPixels = kTile * kTile;

// A tile's rays as structure of arrays (PixelRay's fields, a row of kTile a field), and its
// pixels' state.
struct RayTile {
  enum {
    rx,
    ry,
    rz,
    e1x,
    e1y,
    e1z,
    e2x,
    e2y,
    e2z,
    m11,
    m12,
    m22,
    c11,
    c12 = c11 + 6,
    c22 = c12 + 6,
    kFields = c22 + 6
  };
  double ray[kFields][kPixels];
  double t[kPixels], r[kPixels], g[kPixels], b[kPixels];
  float depth[kPixels];
  long long live[kPixels];  // -1 until the pixel is done
  int row_alive[kTile];
  int alive = kPixels;
};

template <int W>
struct DoubleLanes;
template <>
struct DoubleLanes<2> {
  using V = double __attribute__((vector_size(16)));
  using L = long long __attribute__((vector_size(16)));
};
template <>
struct DoubleLanes<4> {
  using V = double __attribute__((vector_size(32)));
  using L = long long __attribute__((vector_size(32)));
};
// The tile's pixels front to back over its Gaussians, as render_gaussians.cpp's composite()
// takes them a pixel at a time: inside its square, alpha = min(0.99, response) skipped below
// 1/255, the pixel done before a transmittance below 1e-4.
template <int W>
[[gnu::always_inline]] inline void composite_ray_tile(const RayGaussian* gs, const RayReach* reach,
                                                      const uint32_t* list, size_t count, int tx0, int ty0,
                                                      const RayOptions& o, RayTile& s, uint64_t& pairs) {
  const double variance = o.variance;
  using V = typename DoubleLanes<W>::V;
  using L = typename DoubleLanes<W>::L;
  const float inf = std::numeric_limits<float>::infinity();
  for (size_t n = 0; n < count && s.alive > 0; ++n) {
    const RayGaussian& q = gs[list[n]];
    const RayReach& reach_of = reach[list[n]];
    const int ya = std::max(q.y0, ty0), yb = std::min(q.y1, ty0 + kTile);
    const int square_a = std::max(q.x0, tx0), square_b = std::min(q.x1, tx0 + kTile);
    const double tmx = q.to_mean.x(), tmy = q.to_mean.y(), tmz = q.to_mean.z();
    for (int y = ya; y < yb; ++y) {
      if (s.row_alive[y - ty0] == 0) continue;
      int row_a = square_a, row_b = square_b;
      reach_span(reach_of, o.offset, y, row_a, row_b);
      if (row_b <= row_a) continue;
      const int xa = row_a - tx0, xb = row_b - tx0;
      const int row = (y - ty0) * kTile;
      int stopped = 0;
      for (int l = xa & ~(W - 1); l < xb; l += W) {
        const int i = row + l;
        const double* const ray = &s.ray[0][i];  // field k at ray[k * kPixels]
        const V t = load_lanes<V>(ray + kPixels * (RayTile::rx)) * tmx +
                    load_lanes<V>(ray + kPixels * (RayTile::ry)) * tmy +
                    load_lanes<V>(ray + kPixels * (RayTile::rz)) * tmz;
        const V m1 = load_lanes<V>(ray + kPixels * (RayTile::e1x)) * tmx +
                     load_lanes<V>(ray + kPixels * (RayTile::e1y)) * tmy +
                     load_lanes<V>(ray + kPixels * (RayTile::e1z)) * tmz;
        const V m2 = load_lanes<V>(ray + kPixels * (RayTile::e2x)) * tmx +
                     load_lanes<V>(ray + kPixels * (RayTile::e2y)) * tmy +
                     load_lanes<V>(ray + kPixels * (RayTile::e2z)) * tmz;
        V c11 = V{}, c12 = V{}, c22 = V{};
        for (int k = 0; k < 6; ++k)
          c11 += load_lanes<V>(ray + kPixels * (RayTile::c11 + k)) * q.s6[k],
              c12 += load_lanes<V>(ray + kPixels * (RayTile::c12 + k)) * q.s6[k],
              c22 += load_lanes<V>(ray + kPixels * (RayTile::c22 + k)) * q.s6[k];
        const V grow = variance * t * t;
        const V f11 = c11 + grow * load_lanes<V>(ray + kPixels * (RayTile::m11)),
                f12 = c12 + grow * load_lanes<V>(ray + kPixels * (RayTile::m12)),
                f22 = c22 + grow * load_lanes<V>(ray + kPixels * (RayTile::m22));
        const V det = f11 * f22 - f12 * f12;
        const V power = -0.5 * (f22 * m1 * m1 - 2 * f12 * m1 * m2 + f11 * m2 * m2) / det;
        const L valid = (det > 0) & (t != 0) & (power >= q.least_power);
        const V c_det = c11 * c22 - c12 * c12;
        V ratio = valid ? (c_det > 0 ? c_det : V{}) / det : V{};
        for (int k = 0; k < W; ++k) ratio[k] = o.compensate ? __builtin_sqrt(ratio[k]) : 1.0;
        const V response = q.opacity * ratio * exp_by_polynomial<double, V, L>(valid ? power : V{});
        V alpha = valid ? response : V{};
        alpha = alpha < 0.99 ? alpha : V{} + 0.99;
        L lane{};
        for (int k = 0; k < W; ++k) lane[k] = l + k;
        const V tl = load_lanes<V>(s.t + i);
        const L alive = load_lanes<L>(s.live + i);
        const L take = (lane >= xa) & (lane < xb) & alive & (alpha >= 1.0 / 255);
        const V next = tl * (1 - alpha);
        const L stop = take & (next < 1e-4);
        const L add = take & ~stop;
        const V weight = add ? alpha * tl : V{};
        for (int k = 0; k < W; ++k)
          if (add[k] && s.depth[i + k] == inf) s.depth[i + k] = q.depth;
        store_lanes(s.r + i, load_lanes<V>(s.r + i) + weight * double(q.r));
        store_lanes(s.g + i, load_lanes<V>(s.g + i) + weight * double(q.g));
        store_lanes(s.b + i, load_lanes<V>(s.b + i) + weight * double(q.b));
        store_lanes(s.t + i, add ? next : tl);
        store_lanes(s.live + i, stop ? L{} : alive);
        for (int k = 0; k < W; ++k) stopped -= static_cast<int>(stop[k]);  // a mask lane is -1
      }
      pairs += static_cast<uint64_t>(xb - xa);
      s.alive -= stopped, s.row_alive[y - ty0] -= stopped;
    }
  }
}

using RayTileFn = void (*)(const RayGaussian*, const RayReach*, const uint32_t*, size_t, int, int,
                           const RayOptions&, RayTile&, uint64_t&);

void ray_tile_portable(const RayGaussian* gs, const RayReach* reach, const uint32_t* list, size_t count,
                       int tx0, int ty0, const RayOptions& o, RayTile& s, uint64_t& pairs) {
  composite_ray_tile<2>(gs, reach, list, count, tx0, ty0, o, s, pairs);
}

#if defined(__x86_64__)
__attribute__((target("avx2"))) void ray_tile_avx2(const RayGaussian* gs, const RayReach* reach,
                                                   const uint32_t* list, size_t count, int tx0, int ty0,
                                                   const RayOptions& o, RayTile& s, uint64_t& pairs) {
  composite_ray_tile<4>(gs, reach, list, count, tx0, ty0, o, s, pairs);
}
const CpuDispatch<RayTileFn> ray_tile_builds(ray_tile_portable, Isa::avx2, ray_tile_avx2);
#else
const CpuDispatch<RayTileFn> ray_tile_builds(ray_tile_portable, Isa::portable, ray_tile_portable);
#endif

}  // namespace

RayComposite composite_rays(const std::vector<RayGaussian>& gaussians, const Camera& camera,
                            const RayOptions& options, const PixelWindow& window, const float background[3],
                            int threads, bool quiet) {
  const double variance = options.variance;
  const Vec2 offset = options.offset;
  const int width = camera.width(), height = camera.height();
  const PixelWindow win = camera.window_or_whole(window);
  const int tiles_x = (width + kTile - 1) / kTile, tiles_y = (height + kTile - 1) / kTile;
  // Binned by the image of each Gaussian's reach (ray_reach), within its square.
  std::vector<RayReach> reach(gaussians.size());
  in_arena(threads, [&] {
    tbb::parallel_for(size_t{0}, gaussians.size(),
                      [&](size_t k) { reach[k] = ray_reach(gaussians[k], camera, variance); });
  });
  const std::vector<std::vector<uint32_t>> lists = square_tile_lists(
      gaussians.size(), tiles_x, tiles_y,
      [&](size_t k, int& x0, int& y0, int& x1, int& y1) {
        const RayGaussian& g = gaussians[k];
        x0 = g.x0, y0 = g.y0, x1 = g.x1, y1 = g.y1;
      },
      [](size_t k) { return static_cast<uint32_t>(k); },
      [&](size_t k, int x0, int x1, int y0, int y1) {
        const RayReach& r = reach[k];
        return !r.ellipse ||
               least_over(r.qa, r.qb, r.qc, x0 + 0.5 + offset.x() - r.cx, x1 - 0.5 + offset.x() - r.cx,
                          y0 + 0.5 + offset.y() - r.cy, y1 - 0.5 + offset.y() - r.cy) <= 1 + 1e-6;
      });
  RayComposite out;
  out.color = Image(win.width(), win.height());
  out.depth.assign(static_cast<size_t>(win.width()) * win.height(), std::numeric_limits<float>::infinity());
  for (const auto& l : lists) out.tile_lists += l.size();
  std::vector<uint64_t> pairs(lists.size(), 0);
  Progress progress("render", lists.size(), quiet);
  const RayTileFn tile_fn = ray_tile_builds.active();
  in_arena(threads, [&] {
    tbb::parallel_for(0, tiles_x * tiles_y, [&](int t) {
      const int tx = t % tiles_x, ty = t / tiles_x;
      const int x0 = tx * kTile, y0 = ty * kTile;
      if (x0 >= win.x1 || x0 + kTile <= win.x0 || y0 >= win.y1 || y0 + kTile <= win.y0) {
        progress.tick();
        return;
      }
      auto s = std::make_unique<RayTile>();
      for (int y = 0; y < kTile; ++y)
        for (int x = 0; x < kTile; ++x) {
          const int i = y * kTile + x;
          const PixelRay r = pixel_ray(camera, Vec2(x0 + x + 0.5, y0 + y + 0.5) + offset);
          const double fields[RayTile::kFields] = {
              r.r.x(),  r.r.y(),    r.r.z(),    r.e1.x(),   r.e1.y(), r.e1.z(), r.e2.x(), r.e2.y(),
              r.e2.z(), r.m1(0, 0), r.m1(0, 1), r.m1(1, 1), r.c11[0], r.c11[1], r.c11[2], r.c11[3],
              r.c11[4], r.c11[5],   r.c12[0],   r.c12[1],   r.c12[2], r.c12[3], r.c12[4], r.c12[5],
              r.c22[0], r.c22[1],   r.c22[2],   r.c22[3],   r.c22[4], r.c22[5]};
          for (int k = 0; k < RayTile::kFields; ++k) s->ray[k][i] = fields[k];
          s->t[i] = 1, s->r[i] = s->g[i] = s->b[i] = 0;
          s->depth[i] = std::numeric_limits<float>::infinity(), s->live[i] = -1;
        }
      std::fill_n(s->row_alive, kTile, kTile);
      s->alive = kPixels;
      const std::vector<uint32_t>& list = lists[t];
      tile_fn(gaussians.data(), reach.data(), list.data(), list.size(), x0, y0, options, *s, pairs[t]);
      for (int y = std::max(y0, win.y0); y < std::min(y0 + kTile, win.y1); ++y)
        for (int x = std::max(x0, win.x0); x < std::min(x0 + kTile, win.x1); ++x) {
          const int i = (y - y0) * kTile + (x - x0);
          const double left = s->t[i];
          out.color.at(x - win.x0, y - win.y0) = {static_cast<float>(s->r[i] + left * background[0]),
                                                  static_cast<float>(s->g[i] + left * background[1]),
                                                  static_cast<float>(s->b[i] + left * background[2]),
                                                  static_cast<float>(1 - left)};
          out.depth[static_cast<size_t>(y - win.y0) * win.width() + (x - win.x0)] = s->depth[i];
        }
      progress.tick();
    });
  });
  for (uint64_t p : pairs) out.pairs += p;
  return out;
}

}  // namespace splat
