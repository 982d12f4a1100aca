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

namespace {

constexpr int kTile = kGaussianTile;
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
[[gnu::always_inline]] inline void composite_ray_tile(const RayGaussian* gs, const uint32_t* list,
                                                      size_t count, int tx0, int ty0, double variance,
                                                      RayTile& s, uint64_t& pairs) {
  using V = typename DoubleLanes<W>::V;
  using L = typename DoubleLanes<W>::L;
  const float inf = std::numeric_limits<float>::infinity();
  for (size_t n = 0; n < count && s.alive > 0; ++n) {
    const RayGaussian& q = gs[list[n]];
    const int ya = std::max(q.y0, ty0), yb = std::min(q.y1, ty0 + kTile);
    const int xa = std::max(q.x0, tx0) - tx0, xb = std::min(q.x1, tx0 + kTile) - tx0;
    const double tmx = q.to_mean.x(), tmy = q.to_mean.y(), tmz = q.to_mean.z();
    for (int y = ya; y < yb; ++y) {
      if (s.row_alive[y - ty0] == 0) continue;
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
        for (int k = 0; k < W; ++k) ratio[k] = __builtin_sqrt(ratio[k]);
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

using RayTileFn = void (*)(const RayGaussian*, const uint32_t*, size_t, int, int, double, RayTile&,
                           uint64_t&);

void ray_tile_portable(const RayGaussian* gs, const uint32_t* list, size_t count, int tx0, int ty0,
                       double variance, RayTile& s, uint64_t& pairs) {
  composite_ray_tile<2>(gs, list, count, tx0, ty0, variance, s, pairs);
}

#if defined(__x86_64__)
__attribute__((target("avx2"))) void ray_tile_avx2(const RayGaussian* gs, const uint32_t* list, size_t count,
                                                   int tx0, int ty0, double variance, RayTile& s,
                                                   uint64_t& pairs) {
  composite_ray_tile<4>(gs, list, count, tx0, ty0, variance, s, pairs);
}
const CpuDispatch<RayTileFn> ray_tile_builds(ray_tile_portable, Isa::avx2, ray_tile_avx2);
#else
const CpuDispatch<RayTileFn> ray_tile_builds(ray_tile_portable, Isa::portable, ray_tile_portable);
#endif

}  // namespace

RayComposite composite_rays(const std::vector<RayGaussian>& gaussians, const Camera& camera, double variance,
                            const PixelWindow& window, const float background[3], int threads, bool quiet) {
  const int width = camera.width(), height = camera.height();
  const PixelWindow win = camera.window_or_whole(window);
  const int tiles_x = (width + kTile - 1) / kTile, tiles_y = (height + kTile - 1) / kTile;
  const std::vector<std::vector<uint32_t>> lists = square_tile_lists(
      gaussians.size(), tiles_x, tiles_y,
      [&](size_t k, int& x0, int& y0, int& x1, int& y1) {
        const RayGaussian& g = gaussians[k];
        x0 = g.x0, y0 = g.y0, x1 = g.x1, y1 = g.y1;
      },
      [](size_t k) { return static_cast<uint32_t>(k); });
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
          const PixelRay r = pixel_ray(camera, Vec2(x0 + x + 0.5, y0 + y + 0.5));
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
      tile_fn(gaussians.data(), list.data(), list.size(), x0, y0, variance, *s, pairs[t]);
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
