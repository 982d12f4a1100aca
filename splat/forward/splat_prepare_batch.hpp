#pragma once
/// prepare() for up to batch::kWidth splats at once, in single precision, structure of arrays
/// (docs/forward.md, "The splat setup"): the footprint's principal axes and the clip, the
/// support polygon as fixed slots, its corners through the exact map and through A = J^-1, the
/// two boxes and their pixels, each step on all lanes at once.
/// The exact map's rows, the near plane's test and the cut to the face stay in double, as
/// prepare() computes them (the rows are differences of nearly equal terms). A splat the batch
/// does not take (no face map with depth, a support reaching the near plane, a kernel with a
/// turned support) is prepared by prepare(). Internal to the splatter (splat_tiles.cpp).

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "splat/forward/splat_prepare.hpp"

namespace splat::splatting {

namespace batch {

// kWidth floats as one value: GCC's vector extension in the machine's baseline SIMD (an SSE2
// register on x86-64), so every machine runs the same operations in the same order.
constexpr int kWidth = 4;
using V = float __attribute__((vector_size(4 * kWidth)));
using M = int __attribute__((vector_size(4 * kWidth)));  // a lane's mask: all bits, or none

[[gnu::always_inline]] inline V splat_v(float x) {
  return V{} + x;
}
[[gnu::always_inline]] inline V vmin(V a, V b) {
  return b < a ? b : a;
}  // std::min's choice, lane by lane
[[gnu::always_inline]] inline V vmax(V a, V b) {
  return a < b ? b : a;
}
[[gnu::always_inline]] inline V vabs(V a) {
  return a < 0 ? -a : a;
}
[[gnu::always_inline]] inline V vsqrt(V a) {
#if defined(__SSE2__)
  return reinterpret_cast<V>(_mm_sqrt_ps(reinterpret_cast<__m128>(a)));
#else
  for (int l = 0; l < kWidth; ++l) a[l] = std::sqrt(a[l]);
  return a;
#endif
}

// The support's polygon in fixed slots: corner k of the box |du| <= h, then where its edge to
// corner k + 1 crosses the clip's two lines (du . e2 = +-h2), in order along the edge. A slot
// not on the clipped polygon is marked off; the slots kept, in order, are the polygon
// Sutherland-Hodgman's two cuts make (texture_support).
constexpr int kSlots = 12;

struct Lanes {
  V hx, hy;  // the box's half extent, texels
  V j11, j12, j21, j22;
  V x, y;
  V e2x, e2y, h2;
  M clip;
  // the homogeneous screen point of u_k (to_screen (u_k texel, 1)) and its steps a texel
  V cx, cy, cz, sx, sy, sz, tx, ty, tz;
  // the slots: texture offsets, on the polygon or not, and their screen points
  V us[kSlots], vs[kSlots], qx[kSlots], qy[kSlots];
  M on[kSlots];
  V ex0, ey0, ex1, ey1;  // the exact box
  V fx0, fy0, fx1, fy1;  // the first-order box
};

// The minor axis e2 of J J^T and the clip across the major axis (texture_support, from
// principal_footprint's closed form), where may_clip.
[[gnu::always_inline]] inline void clip_lanes(Lanes& L, M may_clip) {
  const V a = L.j11 * L.j11 + L.j12 * L.j12, b = L.j11 * L.j21 + L.j12 * L.j22,
          c = L.j21 * L.j21 + L.j22 * L.j22;
  const V mean = 0.5f * (a + c);
  const V d = vsqrt(vmax(V{}, 0.25f * (a - c) * (a - c) + b * b));
  const V s1 = vsqrt(vmax(V{}, mean + d)), s2 = vsqrt(vmax(V{}, mean - d));
  const V lambda = mean + d;
  const M rows = a >= c;
  V vx = rows ? lambda - c : b, vy = rows ? b : lambda - a;
  const V norm = vsqrt(vx * vx + vy * vy);
  const M some = norm > 0;
  vx = some ? vx / norm : splat_v(1), vy = some ? vy / norm : V{};
  const M flip = (vx < 0) | ((vx == 0) & (vy < 0));
  vx = flip ? -vx : vx, vy = flip ? -vy : vy;
  const V e2x = -vy, e2y = vx;
  const V reach1 = vabs(L.hx * vx) + vabs(L.hy * vy), reach2 = vabs(L.hx * e2x) + vabs(L.hy * e2y);
  const V h2 = 1.41421356f * reach1 * vmax(s2, splat_v(1)) / vmax(s1, splat_v(1));
  L.clip = may_clip & (reach2 > h2 * (1 + 1e-6f));
  L.e2x = L.clip ? e2x : V{}, L.e2y = L.clip ? e2y : splat_v(1);
  L.h2 = L.clip ? h2 : splat_v(std::numeric_limits<float>::infinity());
}

// The slots of the box cut to the slab |du . e2| <= h2 (all of the box where h2 is infinite).
[[gnu::always_inline]] inline void polygon_lanes(Lanes& L) {
  constexpr float kCorner[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (int k = 0; k < 4; ++k) {
    const int next = (k + 1) % 4;
    const V ax = kCorner[k][0] * L.hx, ay = kCorner[k][1] * L.hy;
    const V bx = kCorner[next][0] * L.hx, by = kCorner[next][1] * L.hy;
    const V fa = ax * L.e2x + ay * L.e2y, fb = bx * L.e2x + by * L.e2y;
    L.us[3 * k] = ax, L.vs[3 * k] = ay;
    L.on[3 * k] = vabs(fa) <= L.h2;
    // Each line's crossing where the side changes (as clip() decides it), at the fraction
    // g(a) / (g(a) - g(b)) of its side g = h2 -+ f; the nearer crossing first.
    const V gp0 = L.h2 - fa, gp1 = L.h2 - fb, gm0 = L.h2 + fa, gm1 = L.h2 + fb;
    const M cross_p = (gp0 >= 0) != (gp1 >= 0), cross_m = (gm0 >= 0) != (gm1 >= 0);
    const V tp = cross_p ? gp0 / (gp0 - gp1) : splat_v(2), tm = cross_m ? gm0 / (gm0 - gm1) : splat_v(2);
    const V t1 = vmin(tp, tm), t2 = vmax(tp, tm);
    L.us[3 * k + 1] = ax + (bx - ax) * t1, L.vs[3 * k + 1] = ay + (by - ay) * t1;
    L.us[3 * k + 2] = ax + (bx - ax) * t2, L.vs[3 * k + 2] = ay + (by - ay) * t2;
    L.on[3 * k + 1] = t1 <= 1, L.on[3 * k + 2] = t2 <= 1;
  }
}

// The slots through the exact map and through A = J^-1, and the two boxes over the slots on
// the polygon.
[[gnu::always_inline]] inline void map_lanes(Lanes& L) {
  const V inf = splat_v(std::numeric_limits<float>::infinity());
  // A = J^-1 = adj(J) / det J
  const V det = L.j11 * L.j22 - L.j12 * L.j21;
  const V a11 = L.j22 / det, a12 = -L.j12 / det, a21 = -L.j21 / det, a22 = L.j11 / det;
  L.ex0 = L.ey0 = L.fx0 = L.fy0 = inf;
  L.ex1 = L.ey1 = L.fx1 = L.fy1 = -inf;
  for (int k = 0; k < kSlots; ++k) {
    const V du = L.us[k], dv = L.vs[k];
    const V hx = L.cx + L.sx * du + L.tx * dv, hy = L.cy + L.sy * du + L.ty * dv,
            hz = L.cz + L.sz * du + L.tz * dv;
    const V qx = hx / hz, qy = hy / hz;
    L.qx[k] = qx, L.qy[k] = qy;
    const V fx = L.x + a11 * du + a12 * dv, fy = L.y + a21 * du + a22 * dv;
    const M on = L.on[k];
    L.ex0 = vmin(L.ex0, on ? qx : inf), L.ex1 = vmax(L.ex1, on ? qx : -inf);
    L.ey0 = vmin(L.ey0, on ? qy : inf), L.ey1 = vmax(L.ey1, on ? qy : -inf);
    L.fx0 = vmin(L.fx0, on ? fx : inf), L.fx1 = vmax(L.fx1, on ? fx : -inf);
    L.fy0 = vmin(L.fy0, on ? fy : inf), L.fy1 = vmax(L.fy1, on ? fy : -inf);
  }
}

}  // namespace batch

// Whether prepare_batch takes the splat: a face map with depth, and a support (the box |du| <= h,
// which holds the clipped one) wholly beyond the near plane (cut_at_near_plane's quick test),
// so every corner maps to a bounded point.
template <class K>
bool batch_takes(const Splat& s, const std::vector<FaceMap>& maps, const Vec2& h) {
  if (s.face < 0) return false;
  const FaceMap& m = maps[s.face];
  if (!m.has_depth || !(m.near > 0)) return false;
  const double ds = m.to_screen(2, 0) * s.texel, dt = m.to_screen(2, 1) * s.texel;
  const double d0 = ds * s.u + dt * s.v + m.to_screen(2, 2);
  return d0 - std::abs(ds) * h.x() - std::abs(dt) * h.y() >= m.near;
}

// The splats *splats[i] with footprints *fps[i], i < n <= batch::kWidth, prepared into *out[i]: the
// batch's lanes where batch_takes, prepare() elsewhere.
template <class K>
void prepare_batch(const K& kernel, const Splat* const* splats, const typename K::Footprint* const* fps,
                   int n, const std::vector<FaceMap>& maps, SplatSupport support, double face_reach,
                   int width, int height, Prepared<K>* const* out) {
  if constexpr (requires { kernel.turned_support(*fps[0]); }) {
    for (int i = 0; i < n; ++i)
      prepare(kernel, *splats[i], maps, support, face_reach, width, height, *out[i], *fps[i]);
    return;
  } else {
    // The lanes' inputs as plain floats first (a lane written into a vector value is a load,
    // an insert and a store each time), then loaded whole.
    enum { hx, hy, j11, j12, j21, j22, x, y, cx, cy, cz, sx, sy, sz, tx, ty, tz, clip, kInputs };
    alignas(32) float in[kInputs][batch::kWidth];
    bool take[batch::kWidth];
    for (int l = 0; l < batch::kWidth; ++l) {
      // Lanes past n, and lanes not taken, hold a unit splat: computed and ignored.
      const Splat* s = l < n ? splats[l] : nullptr;
      const Vec2 h = s ? kernel.half_extent(*fps[l]) : Vec2(1, 1);
      take[l] = s && batch_takes<K>(*s, maps, h);
      if (!take[l]) s = nullptr;
      in[hx][l] = static_cast<float>(h.x()), in[hy][l] = static_cast<float>(h.y());
      in[j11][l] = s ? s->j11 : 1, in[j12][l] = s ? s->j12 : 0, in[j21][l] = s ? s->j21 : 0,
      in[j22][l] = s ? s->j22 : 1;
      in[x][l] = s ? s->x : 0, in[y][l] = s ? s->y : 0;
      bool may_clip = false;
      if constexpr (requires { requires K::clip_to_footprint; })
        may_clip = support == SplatSupport::footprint && s && !(s->texel < 1);
      in[clip][l] = may_clip ? 1.0f : 0.0f;
      if (s) {
        // to_screen (u_k texel + du texel, 1): the center in double, the steps a texel
        const Mat3& t = maps[s->face].to_screen;
        const Vec3 c = t * Vec3(s->u * double(s->texel), s->v * double(s->texel), 1.0);
        in[cx][l] = static_cast<float>(c.x()), in[cy][l] = static_cast<float>(c.y()),
        in[cz][l] = static_cast<float>(c.z());
        in[sx][l] = static_cast<float>(t(0, 0) * s->texel),
        in[sy][l] = static_cast<float>(t(1, 0) * s->texel),
        in[sz][l] = static_cast<float>(t(2, 0) * s->texel);
        in[tx][l] = static_cast<float>(t(0, 1) * s->texel),
        in[ty][l] = static_cast<float>(t(1, 1) * s->texel),
        in[tz][l] = static_cast<float>(t(2, 1) * s->texel);
      } else {
        in[cx][l] = in[cy][l] = 0, in[cz][l] = 1;
        in[sx][l] = 1, in[sy][l] = in[sz][l] = 0, in[tx][l] = in[tz][l] = 0, in[ty][l] = 1;
      }
    }
    batch::Lanes L;
    auto load = [&](int i) {
      batch::V v;
      std::memcpy(&v, in[i], sizeof v);
      return v;
    };
    L.hx = load(hx), L.hy = load(hy), L.j11 = load(j11), L.j12 = load(j12), L.j21 = load(j21),
    L.j22 = load(j22), L.x = load(x), L.y = load(y);
    L.cx = load(cx), L.cy = load(cy), L.cz = load(cz), L.sx = load(sx), L.sy = load(sy), L.sz = load(sz),
    L.tx = load(tx), L.ty = load(ty), L.tz = load(tz);
    const batch::M may_clip = load(clip) > 0;
    batch::clip_lanes(L, may_clip);
    batch::polygon_lanes(L);
    batch::map_lanes(L);
    // The results as plain floats, read lane by lane.
    alignas(32) float qx[batch::kSlots][batch::kWidth], qy[batch::kSlots][batch::kWidth],
        box[8][batch::kWidth], clip2[3][batch::kWidth];
    alignas(32) int on[batch::kSlots][batch::kWidth], clipped[batch::kWidth];
    std::memcpy(qx, L.qx, sizeof qx), std::memcpy(qy, L.qy, sizeof qy), std::memcpy(on, L.on, sizeof on);
    const batch::V boxes[8] = {L.ex0, L.ey0, L.ex1, L.ey1, L.fx0, L.fy0, L.fx1, L.fy1};
    std::memcpy(box, boxes, sizeof box);
    const batch::V clips[3] = {L.e2x, L.e2y, L.h2};
    std::memcpy(clip2, clips, sizeof clip2);
    std::memcpy(clipped, &L.clip, sizeof clipped);
    for (int l = 0; l < n; ++l) {
      const Splat& s = *splats[l];
      Prepared<K>& p = *out[l];
      if (!take[l]) {
        prepare(kernel, s, maps, support, face_reach, width, height, p, *fps[l]);
        continue;
      }
      p.splat = &s;
      p.fp = *fps[l];
      p.clip = clipped[l] != 0;
      p.e2x = clip2[0][l], p.e2y = clip2[1][l], p.h2 = p.clip ? clip2[2][l] : 0.0f;
      p.scale = 1;
      p.n = 0;
      for (int k = 0; k < batch::kSlots; ++k)
        if (on[k][l] && p.n < 8) p.qx[p.n] = qx[k][l], p.qy[p.n] = qy[k][l], ++p.n;
      exact_map_rows(maps[s.face], s, p);
      // The first-order box bounds the exact one (prepare()).
      const ScreenBounds bounds = {std::max(box[0][l], box[4][l]), std::max(box[1][l], box[5][l]),
                                   std::min(box[2][l], box[6][l]), std::min(box[3][l], box[7][l])};
      p.box = {first_pixel(bounds.x0), first_pixel(bounds.y0), end_pixel(bounds.x1), end_pixel(bounds.y1)};
      keep_spans(p, bounds);
      p.det = std::abs(double(s.j11) * s.j22 - double(s.j21) * s.j12);
      cut_to_face(maps, s, face_reach, p);
      if (p.clip) p.scale = clipped_scale(kernel, p, width, height);
    }
  }
}

}  // namespace splat::splatting
