#include "mesh/raster/raster.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/base/parallel.hpp"
#include "core/geometry/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

namespace splat {

namespace {

constexpr double kSubpixel = 256.0;  // fixed-point steps per pixel
constexpr double kGuard = 1 << 20;   // guard band beyond the image, in pixels

// A triangle cut by the near plane and the guard band's four sides has at most 3 + 5 corners.
// Fixed-size, so setting up a face allocates nothing.
constexpr int kCorners = 8;
using Polygon = ConvexPolygon<kCorners, Vec3>;  // camera space, or (x, y, unused) on screen

// Against d >= near (d = -z).
Polygon clip_near(const Polygon& in, double near) {
  return clip(in, [&](const Vec3& p) { return -p.z() - near; });
}

// Against one axis-aligned line: keep coordinate[axis] * sign <= limit.
Polygon clip_2d(const Polygon& in, int axis, double sign, double limit) {
  return clip(in, [&](const Vec3& p) { return limit - sign * p[axis]; });
}

struct Fixed {
  int64_t x, y;
};

// A lattice point in fixed point (1/kSubpixel of a cell), within +-2^60 so that differences fit.
Fixed fix(const Vec2& p) {
  constexpr double kLimit = 1152921504606846976.0;  // 2^60
  return Fixed{static_cast<int64_t>(std::llround(std::clamp(p.x() * kSubpixel, -kLimit, kLimit))),
               static_cast<int64_t>(std::llround(std::clamp(p.y() * kSubpixel, -kLimit, kLimit)))};
}

// The edge function, twice the signed area of (a, b, p), exact in 128 bits: a texture's lattice
// (the forward's texels, UVs of +-1000 on a 4096 texture) puts coordinates past 2^31 fixed
// steps, where 64-bit products overflow.
__int128 edge(const Fixed& a, const Fixed& b, int64_t px, int64_t py) {
  return static_cast<__int128>(b.x - a.x) * (py - a.y) - static_cast<__int128>(b.y - a.y) * (px - a.x);
}

// Top-left rule for a positively oriented triangle in y-down screen space: a pixel center on an
// edge belongs to the triangle if the edge is a top edge (horizontal, dx > 0) or a left edge
// (dy < 0). For the reversed edge of a neighbour the test is the complement, so a shared edge's
// pixels go to exactly one side.
bool owns_edge(const Fixed& a, const Fixed& b) {
  const int64_t dx = b.x - a.x, dy = b.y - a.y;
  return dy < 0 || (dy == 0 && dx > 0);
}

template <class Visit>
void fill_triangle(Fixed a, Fixed b, Fixed c, int x_min, int y_min, int x_max, int y_max, Visit&& visit) {
  const __int128 area = edge(a, b, c.x, c.y);
  if (area == 0) return;
  if (area < 0) std::swap(b, c);
  const int64_t x_lo = std::min({a.x, b.x, c.x}), x_hi = std::max({a.x, b.x, c.x});
  const int64_t y_lo = std::min({a.y, b.y, c.y}), y_hi = std::max({a.y, b.y, c.y});
  const int s = static_cast<int>(kSubpixel);
  // Cells whose centers (px + 1/2) * s may lie inside (floor division: coordinates may be negative).
  auto floor_div = [](int64_t v, int64_t d) { return v >= 0 ? v / d : -((-v + d - 1) / d); };
  const int px0 = static_cast<int>(std::max<int64_t>(x_min, floor_div(x_lo, s) - 1));
  const int px1 = static_cast<int>(std::min<int64_t>(x_max - 1, floor_div(x_hi, s) + 1));
  const int py0 = static_cast<int>(std::max<int64_t>(y_min, floor_div(y_lo, s) - 1));
  const int py1 = static_cast<int>(std::min<int64_t>(y_max - 1, floor_div(y_hi, s) + 1));
  const bool own_ab = owns_edge(a, b), own_bc = owns_edge(b, c), own_ca = owns_edge(c, a);
  for (int py = py0; py <= py1; ++py) {
    const int64_t cy = static_cast<int64_t>(py) * s + s / 2;
    for (int px = px0; px <= px1; ++px) {
      const int64_t cx = static_cast<int64_t>(px) * s + s / 2;
      const __int128 e0 = edge(a, b, cx, cy), e1 = edge(b, c, cx, cy), e2 = edge(c, a, cx, cy);
      if ((e0 > 0 || (e0 == 0 && own_ab)) && (e1 > 0 || (e1 == 0 && own_bc)) &&
          (e2 > 0 || (e2 == 0 && own_ca)))
        visit(px, py);
    }
  }
}

}  // namespace

LatticeTriangle::LatticeTriangle(const Vec2& pa, const Vec2& pb, const Vec2& pc) {
  Fixed a = fix(pa), b = fix(pb), c = fix(pc);
  const __int128 area = edge(a, b, c.x, c.y);
  m_empty = area == 0;
  if (area < 0) std::swap(b, c);
  m_ax = a.x, m_ay = a.y, m_bx = b.x, m_by = b.y, m_cx = c.x, m_cy = c.y;
  m_own_ab = owns_edge(a, b), m_own_bc = owns_edge(b, c), m_own_ca = owns_edge(c, a);
}

bool LatticeTriangle::covers(int i, int j) const {
  if (m_empty) return false;
  const int s = static_cast<int>(kSubpixel);
  const int64_t cx = static_cast<int64_t>(i) * s + s / 2, cy = static_cast<int64_t>(j) * s + s / 2;
  const Fixed a{m_ax, m_ay}, b{m_bx, m_by}, c{m_cx, m_cy};
  const __int128 e0 = edge(a, b, cx, cy), e1 = edge(b, c, cx, cy), e2 = edge(c, a, cx, cy);
  return (e0 > 0 || (e0 == 0 && m_own_ab)) && (e1 > 0 || (e1 == 0 && m_own_bc)) &&
         (e2 > 0 || (e2 == 0 && m_own_ca));
}

void for_each_covered_pixel(const Vec2& a, const Vec2& b, const Vec2& c, int width, int height,
                            const std::function<void(int, int)>& visit) {
  fill_triangle(fix(a), fix(b), fix(c), 0, 0, width, height, visit);
}

void for_each_covered_pixel_in(const Vec2& a, const Vec2& b, const Vec2& c, int x_min, int y_min, int x_max,
                               int y_max, const std::function<void(int, int)>& visit) {
  fill_triangle(fix(a), fix(b), fix(c), x_min, y_min, x_max, y_max, visit);
}

uint64_t count_covered_pixels_in(const Vec2& a, const Vec2& b, const Vec2& c, int x_min, int y_min, int x_max,
                                 int y_max) {
  uint64_t n = 0;
  fill_triangle(fix(a), fix(b), fix(c), x_min, y_min, x_max, y_max, [&](int, int) { ++n; });
  return n;
}

GBuffer rasterize(const Camera& camera, const std::vector<const TriangleMesh*>& objects, RasterStats& stats,
                  int threads, const PixelWindow& window) {
  const PixelWindow win = camera.window_or_whole(window);
  const int image_width = camera.width(), image_height = camera.height();
  const bool windowed = win != PixelWindow{0, 0, image_width, image_height};
  GBuffer g;
  g.frame = win;
  g.width = win.width();
  g.height = win.height();
  assign_touched(g.face, static_cast<size_t>(g.width) * g.height, -1, threads);
  assign_touched(g.depth, g.face.size(), std::numeric_limits<float>::infinity(), threads);
  const double near = camera.spec().near;
  // Phase 1, per face in parallel: camera space, near and guard-band clipping, the screen
  // polygon in fixed point. Faces keep their global order.
  struct Setup {
    enum { edge_on, behind, off_screen, drawn } kind = off_screen;
    Mat3 inverse;
    // The screen polygon in fixed point, in 32 bits: inside the guard band, |x| * kSubpixel
    // < 2^29 for any image under 2^20 pixels wide.
    int32_t fx[kCorners], fy[kCorners];
    int n = 0;
    int y0 = 0, y1 = 0;  ///< rows the polygon may cover, [y0, y1]
  };
  std::vector<std::pair<int, int>> index;  // (object, face) in order
  for (size_t o = 0; o < objects.size(); ++o)
    for (size_t f = 0; f < objects[o]->face_count(); ++f)
      index.emplace_back(static_cast<int>(o), static_cast<int>(f));
  std::vector<Setup> setups(index.size());
  in_arena(threads, [&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, index.size(), 1024), [&](const auto& range) {
      for (size_t k = range.begin(); k != range.end(); ++k) {
        const TriangleMesh& mesh = *objects[index[k].first];
        const int f = index[k].second;
        Setup& su = setups[k];
        Polygon poly;
        for (int c = 0; c < 3; ++c) poly.push(camera.to_camera(mesh.corner(f, c)));
        Mat3 m;
        for (int c = 0; c < 3; ++c) m.col(c) = camera.homogeneous(poly.v[c]);
        const double scale = m.cwiseAbs().maxCoeff();
        if (!(std::abs((m / scale).determinant()) > 1e-14)) {
          su.kind = Setup::edge_on;
          continue;
        }
        // A window's raster: a face wholly in front of the near plane whose screen box misses the
        // window (by a pixel's margin) covers none of its pixels, and is not set up further.
        if (windowed) {
          double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
          bool in_front = true;
          for (int c = 0; c < 3 && in_front; ++c) {
            in_front = -poly.v[c].z() >= near;
            const Vec3& h = m.col(c);
            x_lo = std::min(x_lo, h.x() / h.z()), x_hi = std::max(x_hi, h.x() / h.z());
            y_lo = std::min(y_lo, h.y() / h.z()), y_hi = std::max(y_hi, h.y() / h.z());
          }
          if (in_front && (x_hi < win.x0 - 1 || x_lo > win.x1 + 1 || y_hi < win.y0 - 1 || y_lo > win.y1 + 1))
            continue;
        }
        poly = clip_near(poly, near);
        if (poly.n < 3) {
          su.kind = Setup::behind;
          continue;
        }
        for (int c = 0; c < poly.n; ++c) {
          const Vec3 h = camera.homogeneous(poly.v[c]);
          poly.v[c] = Vec3(h.x() / h.z(), h.y() / h.z(), 0);
        }
        poly = clip_2d(poly, 0, 1, image_width + kGuard);
        poly = clip_2d(poly, 0, -1, kGuard);
        poly = clip_2d(poly, 1, 1, image_height + kGuard);
        poly = clip_2d(poly, 1, -1, kGuard);
        if (poly.n < 3) continue;
        su.kind = Setup::drawn;
        su.inverse = m.inverse();
        double y_lo = 1e300, y_hi = -1e300;
        su.n = poly.n;
        for (int c = 0; c < poly.n; ++c) {
          const Vec3& p = poly.v[c];
          su.fx[c] = static_cast<int32_t>(std::llround(p.x() * kSubpixel));
          su.fy[c] = static_cast<int32_t>(std::llround(p.y() * kSubpixel));
          y_lo = std::min(y_lo, p.y()), y_hi = std::max(y_hi, p.y());
        }
        su.y0 = static_cast<int>(std::floor(y_lo)) - 1, su.y1 = static_cast<int>(std::ceil(y_hi)) + 1;
      }
    });
  });
  // Sized first: grown by doubling, the face list would be copied into fresh pages inside this
  // serial loop.
  std::vector<int32_t> drawn;  // setups index of each face id
  const size_t drawn_count =
      std::count_if(setups.begin(), setups.end(), [](const Setup& su) { return su.kind == Setup::drawn; });
  drawn.reserve(drawn_count);
  g.faces.reserve(drawn_count);
  for (size_t k = 0; k < setups.size(); ++k) {
    ++stats.faces;
    const Setup& su = setups[k];
    if (su.kind == Setup::edge_on) ++stats.edge_on;
    if (su.kind == Setup::behind) ++stats.behind;
    if (su.kind != Setup::drawn) continue;
    drawn.push_back(static_cast<int32_t>(k));
    g.faces.push_back({index[k].first, index[k].second, su.inverse});
  }
  // Phase 2, per band of rows in parallel: the band's faces in id order, each band writing only
  // its own rows, so every pixel sees the same faces in the same order for any thread count.
  // Each band gets its list of faces first (a counting sort by band): scanning every face for
  // every band read a cache line per face per band, 280 MB for the bunny at 1024^2.
  constexpr int kBand = 16;
  const int bands = (image_height + kBand - 1) / kBand;
  auto band_range = [&](const Setup& su) {  // the bands [b0, b1] its rows meet (b0 > b1: none)
    if (su.y1 < win.y0 || su.y0 >= win.y1) return std::pair{1, 0};
    return std::pair{std::max(su.y0, win.y0) / kBand, std::min(su.y1, win.y1 - 1) / kBand};
  };
  std::vector<uint32_t> band_start(bands + 1, 0), band_faces;
  for (int32_t k : drawn) {
    const auto [b0, b1] = band_range(setups[k]);
    for (int b = b0; b <= b1; ++b) ++band_start[b + 1];
  }
  for (int b = 0; b < bands; ++b) band_start[b + 1] += band_start[b];
  band_faces.resize(band_start.back());
  {
    std::vector<uint32_t> fill(band_start.begin(), band_start.end() - 1);
    for (size_t id = 0; id < drawn.size(); ++id) {
      const Setup& su = setups[drawn[id]];
      const auto [b0, b1] = band_range(su);
      for (int b = b0; b <= b1; ++b) band_faces[fill[b]++] = static_cast<uint32_t>(id);
    }
  }
  in_arena(threads, [&] {
    tbb::parallel_for(0, bands, [&](int band) {
      const int y_min = std::max(win.y0, band * kBand), y_max = std::min(win.y1, band * kBand + kBand);
      if (y_min >= y_max) return;
      for (uint32_t n = band_start[band]; n < band_start[band + 1]; ++n) {
        const uint32_t id = band_faces[n];
        const Setup& su = setups[drawn[id]];
        const Mat3& inv = g.faces[id].screen_to_bary;
        auto fixed = [&](int c) { return Fixed{su.fx[c], su.fy[c]}; };
        for (int k = 1; k + 1 < su.n; ++k)
          fill_triangle(fixed(0), fixed(k), fixed(k + 1), win.x0, y_min, win.x1, y_max, [&](int px, int py) {
            const Vec3 mu = inv * Vec3(px + 0.5, py + 0.5, 1);
            const double sum = mu.sum();
            if (!(sum > 0)) return;
            const float d = static_cast<float>(1 / sum);
            const size_t i = g.index(px, py);
            if (d < g.depth[i]) {
              g.depth[i] = d;
              g.face[i] = static_cast<int32_t>(id);
            }
          });
      }
    });
  });
  for (int32_t f : g.face) stats.pixels += f >= 0;
  return g;
}

}  // namespace splat
