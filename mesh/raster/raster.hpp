#pragma once
/// The screen-space rasterizer: z-buffer, face id per pixel, near-plane clipping, the top-left
/// fill rule, perspective-correct barycentrics.
///
/// For a triangle with camera-space corners P_i, the columns of M = K [P0 P1 P2] are its
/// homogeneous screen corners; for a pixel x, mu = M^-1 (x, y, 1) are barycentrics up to a
/// factor, lambda = mu / sum(mu), and the depth is d = 1 / sum(mu) (K P = d (x, y, 1) with
/// P = sum lambda_i P_i). So M^-1 is all a pixel needs of its face, and the map from screen to
/// texture is the homography [U; 1] M^-1 (paper Eq. 1). Edges are evaluated in 64-bit fixed
/// point (1/256 pixel), so a shared edge is tested identically from both sides and the top-left
/// rule gives each pixel to exactly one of two triangles that share an edge.

#include <cstdint>
#include <functional>
#include <vector>

#include "mesh/camera/camera.hpp"
#include "mesh/data/triangle_mesh.hpp"

namespace splat {

struct ScreenFace {
  int object = 0, face = 0;
  Mat3 screen_to_bary;  ///< M^-1
};

/// The depth pass of the pixels of `frame` (the whole image, or a window of it, in the image's
/// coordinates): its planes hold the frame's pixels alone, row by row, so a window costs its own
/// pixels. width and height are the frame's.
struct GBuffer {
  PixelWindow frame;
  int width = 0, height = 0;
  std::vector<int32_t> face;  ///< index into the faces list, -1 where nothing is seen
  std::vector<float> depth;   ///< d = -z in camera space; +inf where nothing is seen
  std::vector<ScreenFace> faces;

  /// Image pixel (x, y)'s place in the planes; (x, y) inside the frame.
  size_t index(int x, int y) const { return static_cast<size_t>(y - frame.y0) * width + (x - frame.x0); }
  int32_t face_at(int x, int y) const { return face[index(x, y)]; }
  /// Perspective-correct barycentrics of pixel position x on face `f`.
  Vec3 barycentrics(int32_t f, const Vec2& x) const {
    const Vec3 mu = faces[f].screen_to_bary * Vec3(x.x(), x.y(), 1);
    return mu / mu.sum();
  }
};

struct RasterStats {
  uint64_t faces = 0;
  uint64_t behind = 0;   ///< wholly behind the near plane
  uint64_t edge_on = 0;  ///< seen edge-on (plane through the eye): no area on screen
  uint64_t pixels = 0;   ///< pixels covered at the end
};

/// Calls visit(px, py) for every pixel whose center the triangle covers under the top-left rule,
/// in the same fixed-point arithmetic as `rasterize` (screen coordinates, pixels).
void for_each_covered_pixel(const Vec2& a, const Vec2& b, const Vec2& c, int width, int height,
                            const std::function<void(int, int)>& visit);

/// The same over the lattice cells [x_min, x_max) x [y_min, y_max), which may be negative or
/// beyond any image: texel lattices of UV triangles outside [0, 1] (wrap addressing).
void for_each_covered_pixel_in(const Vec2& a, const Vec2& b, const Vec2& c, int x_min, int y_min, int x_max,
                               int y_max, const std::function<void(int, int)>& visit);

/// The number of cells for_each_covered_pixel_in visits, without a call per cell.
uint64_t count_covered_pixels_in(const Vec2& a, const Vec2& b, const Vec2& c, int x_min, int y_min, int x_max,
                                 int y_max);

/// One triangle on a lattice (pixels, or texels of one pyramid level), in the same fixed-point
/// arithmetic and top-left rule as the functions above: covers(i, j) says whether the center
/// (i + 1/2, j + 1/2) belongs to it. For point queries, e.g. a quadtree over texture levels.
class LatticeTriangle {
 public:
  LatticeTriangle(const Vec2& a, const Vec2& b, const Vec2& c);
  bool empty() const { return m_empty; }
  bool covers(int i, int j) const;

 private:
  int64_t m_ax, m_ay, m_bx, m_by, m_cx, m_cy;
  bool m_empty = true;
  bool m_own_ab, m_own_bc, m_own_ca;
};

/// Rasterizes every face of every object (in world space) in order; ties keep the first.
/// Faces are set up in parallel, then filled band by band of rows; every pixel sees the faces
/// in their order, so the result is identical for any thread count (0: all cores). With a
/// `window`, the buffer is that window's (GBuffer::frame), each pixel as the whole image's raster
/// fills it: faces are clipped to the image, not the window, so their fixed-point edges are the
/// same. `stats.pixels` counts the frame's covered pixels.
GBuffer rasterize(const Camera& camera, const std::vector<const TriangleMesh*>& objects, RasterStats& stats,
                  int threads = 0, const PixelWindow& window = {});

}  // namespace splat
