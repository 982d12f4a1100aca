#include "splat/gaussians/composite_affine.hpp"

#pragma GCC diagnostic ignored "-Wpsabi"  // 8-lane vectors pass only within the AVX2 build

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/base/cpu_dispatch.hpp"
#include "core/base/parallel.hpp"
#include "core/base/progress.hpp"
#include "splat/gaussians/tile_lists.hpp"

namespace splat {

namespace {

constexpr int kTile = kGaussianTile;
constexpr float kMinAlpha = 1.0f / 255, kMaxAlpha = 0.99f, kMinTransmittance = 1e-4f;

// Whether the Gaussian's o G may reach 1/255 at a pixel centre of [x0, x1) x [y0, y1): o
// exp(-e / 2) >= 1/255 needs e <= 2 ln(255 o). A margin of 1e-3 keeps every tile the exact test
// could take.
bool reaches(const AffineGaussian& g, int x0, int x1, int y0, int y1) {
  const double most = g.most;
  if (!(most >= 0)) return false;
  const double qa = g.qa, qb = g.qb, qc = g.qc;
  if (!(qa > 0 && qc > 0 && 4 * qa * qc - qb * qb > 0)) return true;  // not an ellipse: its square decides
  return least_over(qa, qb, qc, x0 + 0.5 - g.mx, x1 - 0.5 - g.mx, y0 + 0.5 - g.my, y1 - 0.5 - g.my) <= most;
}

// W lanes of floats, GCC's vector extension: 4 (an SSE2 register, every x86-64 machine) or 8
// (AVX2). Each lane's operations are the same either way, so the two builds give the same bytes.
template <int W>
struct LaneTypes;
template <>
struct LaneTypes<4> {
  using V = float __attribute__((vector_size(16)));
  using I = int __attribute__((vector_size(16)));
};
template <>
struct LaneTypes<8> {
  using V = float __attribute__((vector_size(32)));
  using I = int __attribute__((vector_size(32)));
};
template <int W>
struct Lanes {
  using V = typename LaneTypes<W>::V;
  using I = typename LaneTypes<W>::I;
  [[gnu::always_inline]] static V load(const float* p) { return load_lanes<V>(p); }
  [[gnu::always_inline]] static I loadi(const int* p) { return load_lanes<I>(p); }
  [[gnu::always_inline]] static void store(float* p, V v) { store_lanes(p, v); }
  [[gnu::always_inline]] static void storei(int* p, I v) { store_lanes(p, v); }
  // fast_exp on the lanes: its operations in its order, so the same values.
  [[gnu::always_inline]] static V exp(V x) { return exp_by_polynomial<float, V, I>(x); }
  // erfc(z) for z >= 0 to a relative 1.2e-7 (Numerical Recipes' erfcc, a Chebyshev fit of
  // erfc(z) e^(z^2) in t = 1 / (1 + z / 2)), its exp by exp() above.
  [[gnu::always_inline]] static V erfc(V z) {
    const V t = 1.0f / (1.0f + 0.5f * z);
    V p = V{} + 0.17087277f;
    for (const float c : {-0.82215223f, 1.48851587f, -1.13520398f, 0.27886807f, -0.18628806f, 0.09678418f,
                          0.37409196f, 1.00002368f, -1.26551223f})
      p = p * t + c;
    return t * exp(p - z * z);
  }
  // The integral of exp(-u^2 / (2 s^2)) over [u - 1/2, u + 1/2] (render_gaussians.cpp's
  // box_integral), the two erf by erfc of their magnitudes so the tails do not cancel.
  [[gnu::always_inline]] static V box_integral(V u, float s) {
    if (!(s > 1e-12f)) return V{};
    const float k = 1 / (s * 1.41421356f);
    const V a = (u - 0.5f) * k, b = (u + 0.5f) * k;
    const V ea = erfc(a < 0 ? -a : a), eb = erfc(b < 0 ? -b : b);
    const V diff = a >= 0 ? ea - eb : (b <= 0 ? eb - ea : 2.0f - ea - eb);
    return (s * 1.25331414f) * diff;  // s sqrt(pi / 2)
  }
  static constexpr I iota() {
    I v{};
    for (int l = 0; l < W; ++l) v[l] = l;
    return v;
  }
};

// A tile's pixels, front to back over its Gaussians: every pixel tests each Gaussian as the
// definition does (inside its square, o G >= 1/255, done before a transmittance below 1e-4),
// kTile pixels of a row a step.
struct TileState {
  float t[kTile * kTile], r[kTile * kTile], g[kTile * kTile], b[kTile * kTile], depth[kTile * kTile];
  int live[kTile * kTile];  // 1 until the pixel is done
  int row_alive[kTile];     // the pixels of each row not done
  int alive = kTile * kTile;
};

template <int W, AffineResponse kResponse>
[[gnu::always_inline]] inline void composite_tile(const AffineGaussian* gs, const uint32_t* list,
                                                  size_t count, int tx0, int ty0, TileState& s,
                                                  uint64_t& pairs) {
  using L = Lanes<W>;
  using V = typename L::V;
  using I = typename L::I;
  const float inf = std::numeric_limits<float>::infinity();
  std::fill_n(s.t, kTile * kTile, 1.0f);
  std::fill_n(s.r, kTile * kTile, 0.0f), std::fill_n(s.g, kTile * kTile, 0.0f);
  std::fill_n(s.b, kTile * kTile, 0.0f), std::fill_n(s.depth, kTile * kTile, inf);
  std::fill_n(s.live, kTile * kTile, 1);
  std::fill_n(s.row_alive, kTile, kTile);
  s.alive = kTile * kTile;
  for (size_t n = 0; n < count && s.alive > 0; ++n) {
    const AffineGaussian& q = gs[list[n]];
    const int ya = std::max(q.y0, ty0), yb = std::min(q.y1, ty0 + kTile);
    const int xa = std::max(q.x0, tx0) - tx0, xb = std::min(q.x1, tx0 + kTile) - tx0;
    // Offsets from the mean in double, once a tile, then small floats (exact steps of a pixel).
    const float ox = static_cast<float>(tx0 + 0.5 - q.mx);
    const float qa = q.qa, qb = q.qb, qc = q.qc, o = q.opacity, cr = q.r, cg = q.g, cb = q.b, d = q.depth;
    const bool ellipse = qa > 0 && qc > 0 && 4 * qa * qc - qb * qb > 0;
    for (int y = ya; y < yb; ++y) {
      if (s.row_alive[y - ty0] == 0) continue;
      const float dy = static_cast<float>(y + 0.5 - q.my);
      // The row's lanes where d^T Q d <= most (the roots of a quadratic in dx), a lane to spare
      // each side; the others cannot reach 1/255.
      int la = xa, lb = xb;
      if (ellipse) {
        const float disc = (qb * dy) * (qb * dy) - 4 * qa * (qc * dy * dy - q.most);
        if (!(disc >= 0)) continue;
        const float root = std::sqrt(disc), lo = (-qb * dy - root) / (2 * qa) - ox,
                    hi = (-qb * dy + root) / (2 * qa) - ox;
        la = std::max(la, static_cast<int>(std::max(lo, -1.0f)) - 1);
        lb = std::min(lb, static_cast<int>(std::min(hi, float(kTile))) + 2);
        if (la >= lb) continue;
      }
      const int row = (y - ty0) * kTile;
      float* __restrict t = s.t + row;
      float* __restrict r = s.r + row;
      float* __restrict g = s.g + row;
      float* __restrict b = s.b + row;
      float* __restrict depth = s.depth + row;
      int* __restrict live = s.live + row;
      int stopped = 0;
      for (int l = la & ~(W - 1); l < lb; l += W) {
        const I lane_i = L::iota() + l;
        const V dx = ox + __builtin_convertvector(lane_i, V);
        V alpha;
        if constexpr (kResponse == AffineResponse::splat) {
          const V power = -0.5f * (qa * dx * dx + qb * dx * dy + qc * dy * dy);
          const V g_exp = o * L::exp(power);
          alpha = power > 0 ? V{} : g_exp;
        } else {
          const V u1 = q.e11 * dx + q.e21 * dy, u2 = q.e12 * dx + q.e22 * dy;
          alpha = o * L::box_integral(u1, q.s1) * L::box_integral(u2, q.s2);
        }
        alpha = alpha < kMaxAlpha ? alpha : V{} + kMaxAlpha;
        const V tl = L::load(t + l), dl = L::load(depth + l);
        const I alive = L::loadi(live + l);
        const I take = (lane_i >= xa) & (lane_i < xb) & (alive != 0) & (alpha >= kMinAlpha);
        const V next = tl * (1 - alpha);
        const I stop = take & (next < kMinTransmittance);
        const I add = take & ~stop;
        const V weight = add ? alpha * tl : V{};
        L::store(depth + l, add & (dl == inf) ? V{} + d : dl);
        L::store(r + l, L::load(r + l) + weight * cr);
        L::store(g + l, L::load(g + l) + weight * cg);
        L::store(b + l, L::load(b + l) + weight * cb);
        L::store(t + l, add ? next : tl);
        L::storei(live + l, stop ? I{} : alive);
        for (int k = 0; k < W; ++k) stopped -= stop[k];  // a mask lane is -1
      }
      pairs += static_cast<uint64_t>(lb - la);
      s.alive -= stopped, s.row_alive[y - ty0] -= stopped;
    }
  }
}

using TileFn = void (*)(const AffineGaussian*, const uint32_t*, size_t, int, int, TileState&, uint64_t&);

template <AffineResponse kResponse>
void composite_tile_portable(const AffineGaussian* gs, const uint32_t* list, size_t count, int tx0, int ty0,
                             TileState& s, uint64_t& pairs) {
  composite_tile<4, kResponse>(gs, list, count, tx0, ty0, s, pairs);
}

#if defined(__x86_64__)
template <AffineResponse kResponse>
__attribute__((target("avx2"))) void composite_tile_avx2(const AffineGaussian* gs, const uint32_t* list,
                                                         size_t count, int tx0, int ty0, TileState& s,
                                                         uint64_t& pairs) {
  composite_tile<8, kResponse>(gs, list, count, tx0, ty0, s, pairs);
}
const CpuDispatch<TileFn> splat_tile_builds(composite_tile_portable<AffineResponse::splat>, Isa::avx2,
                                            composite_tile_avx2<AffineResponse::splat>);
const CpuDispatch<TileFn> integral_tile_builds(composite_tile_portable<AffineResponse::pixel_integral>,
                                               Isa::avx2,
                                               composite_tile_avx2<AffineResponse::pixel_integral>);
#else
const CpuDispatch<TileFn> splat_tile_builds(composite_tile_portable<AffineResponse::splat>, Isa::portable,
                                            composite_tile_portable<AffineResponse::splat>);
const CpuDispatch<TileFn> integral_tile_builds(composite_tile_portable<AffineResponse::pixel_integral>,
                                               Isa::portable,
                                               composite_tile_portable<AffineResponse::pixel_integral>);
#endif

TileFn tile_build(AffineResponse response) {
  return (response == AffineResponse::splat ? splat_tile_builds : integral_tile_builds).active();
}

}  // namespace

AffineComposite composite_affine(const std::vector<AffineGaussian>& gaussians, AffineResponse response,
                                 int width, int height, const PixelWindow& window, const float background[3],
                                 int threads, bool quiet) {
  const TileFn composite_tile_in = tile_build(response);
  const PixelWindow win = window.empty() ? PixelWindow{0, 0, width, height} : window;
  const int tiles_x = (width + kTile - 1) / kTile, tiles_y = (height + kTile - 1) / kTile;
  const int tx_lo = win.x0 / kTile, tx_hi = (win.x1 - 1) / kTile, ty_lo = win.y0 / kTile,
            ty_hi = (win.y1 - 1) / kTile;
  // Binning: each Gaussian to the tiles within the window that its ellipse reaches.
  std::vector<uint32_t> start(static_cast<size_t>(tiles_x) * tiles_y + 1, 0);
  auto for_tiles = [&](const AffineGaussian& g, auto&& f) {
    for (int ty = std::max(ty_lo, g.y0 / kTile); ty <= std::min(ty_hi, (g.y1 - 1) / kTile); ++ty)
      for (int tx = std::max(tx_lo, g.x0 / kTile); tx <= std::min(tx_hi, (g.x1 - 1) / kTile); ++tx) {
        const int x0 = std::max(tx * kTile, g.x0), x1 = std::min((tx + 1) * kTile, g.x1),
                  y0 = std::max(ty * kTile, g.y0), y1 = std::min((ty + 1) * kTile, g.y1);
        if (x1 > x0 && y1 > y0 && reaches(g, x0, x1, y0, y1)) f(static_cast<size_t>(ty) * tiles_x + tx);
      }
  };
  // Each Gaussian's tiles, counted then written into one flat array, both in parallel (the
  // ellipse tests), then gathered by tile in compositing order: each tile's list front to back.
  std::vector<uint32_t> first(gaussians.size() + 1, 0), tiles;
  in_arena(threads, [&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, gaussians.size(), 4096), [&](const auto& range) {
      for (size_t i = range.begin(); i != range.end(); ++i) {
        uint32_t k = 0;
        for_tiles(gaussians[i], [&](size_t) { ++k; });
        first[i + 1] = k;
      }
    });
  });
  for (size_t i = 0; i < gaussians.size(); ++i) first[i + 1] += first[i];
  tiles.resize(first.back());
  in_arena(threads, [&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, gaussians.size(), 4096), [&](const auto& range) {
      for (size_t i = range.begin(); i != range.end(); ++i) {
        uint32_t k = first[i];
        for_tiles(gaussians[i], [&](size_t t) { tiles[k++] = static_cast<uint32_t>(t); });
      }
    });
  });
  for (uint32_t t : tiles) ++start[t + 1];
  for (size_t t = 0; t + 1 < start.size(); ++t) start[t + 1] += start[t];
  std::vector<uint32_t> tile_of(start.back()), fill(start.begin(), start.end() - 1);
  for (size_t i = 0; i < gaussians.size(); ++i)
    for (uint32_t k = first[i]; k < first[i + 1]; ++k) tile_of[fill[tiles[k]]++] = static_cast<uint32_t>(i);
  AffineComposite out;
  out.color = Image(win.width(), win.height());
  out.depth.assign(static_cast<size_t>(win.width()) * win.height(), std::numeric_limits<float>::infinity());
  out.tile_lists = tile_of.size();
  std::vector<uint64_t> pairs(start.size() - 1, 0);
  Progress progress("render", static_cast<size_t>(tx_hi - tx_lo + 1) * (ty_hi - ty_lo + 1), quiet);
  in_arena(threads, [&] {
    tbb::parallel_for(ty_lo * tiles_x, (ty_hi + 1) * tiles_x, [&](int t) {
      const int tx = t % tiles_x, ty = t / tiles_x;
      if (tx < tx_lo || tx > tx_hi) return;
      TileState s;
      composite_tile_in(gaussians.data(), tile_of.data() + start[t], start[t + 1] - start[t], tx * kTile,
                        ty * kTile, s, pairs[t]);
      for (int y = std::max(ty * kTile, win.y0); y < std::min((ty + 1) * kTile, win.y1); ++y)
        for (int x = std::max(tx * kTile, win.x0); x < std::min((tx + 1) * kTile, win.x1); ++x) {
          const int i = (y - ty * kTile) * kTile + (x - tx * kTile);
          const float t_left = s.t[i];
          out.color.at(x - win.x0, y - win.y0) = {s.r[i] + t_left * background[0],
                                                  s.g[i] + t_left * background[1],
                                                  s.b[i] + t_left * background[2], 1 - t_left};
          out.depth[static_cast<size_t>(y - win.y0) * win.width() + (x - win.x0)] = s.depth[i];
        }
      progress.tick();
    });
  });
  for (uint64_t p : pairs) out.pairs += p;
  return out;
}

void pixel_integral_bound(AffineGaussian& g) {
  const double m = 2 * std::log(255.0 * g.opacity) * (1 + 1e-3) + 1e-3;
  if (!(m >= 0)) {
    g.most = -1;
    return;
  }
  const double grow = std::sqrt(0.5) + 1e-3;  // the pixel's half-diagonal, and a margin
  const double a1 = g.s1 * std::sqrt(m) + grow, a2 = g.s2 * std::sqrt(m) + grow;
  const double w1 = 1 / (a1 * a1), w2 = 1 / (a2 * a2);
  // d^T Q d = (e1 . d)^2 / a1^2 + (e2 . d)^2 / a2^2
  g.qa = static_cast<float>(g.e11 * g.e11 * w1 + g.e12 * g.e12 * w2);
  g.qb = static_cast<float>(2 * (g.e11 * g.e21 * w1 + g.e12 * g.e22 * w2));
  g.qc = static_cast<float>(g.e21 * g.e21 * w1 + g.e22 * g.e22 * w2);
  g.most = 1;
}

double bare_pair_rate(int threads) {
  // 512 faint Gaussians over one tile (alpha 0.005: the transmittance ends at 0.08), composited
  // on every tile of 64 x 64 of them, each thread its own.
  std::vector<AffineGaussian> gs(512);
  for (AffineGaussian& g : gs)
    g = {8.0, 8.0, 1e-4f, 0.0f, 1e-4f, 0.005f, 0.5f, 0.5f, 0.5f, 1.0f, affine_reach(0.005),
         0,   0,   kTile, kTile};
  std::vector<uint32_t> list(gs.size());
  for (uint32_t i = 0; i < list.size(); ++i) list[i] = i;
  constexpr int kTiles = 4096;
  std::vector<uint64_t> pairs(kTiles, 0);
  std::vector<float> sink(kTiles, 0);
  const auto start = std::chrono::steady_clock::now();
  in_arena(threads, [&] {
    tbb::parallel_for(0, kTiles, [&](int t) {
      TileState s;
      splat_tile_builds.active()(gs.data(), list.data(), list.size(), 0, 0, s, pairs[t]);
      sink[t] = s.r[t % (kTile * kTile)];
    });
  });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  uint64_t total = 0;
  for (size_t t = 0; t < pairs.size(); ++t) total += pairs[t] * (sink[t] > 0);
  return total / seconds;
}

}  // namespace splat
