#pragma once
/// One face's surface samples (docs/design.md section 5, steps 1-2; docs/forward.md): its texels
/// by rows where it lies at level 0, else the quadtree walk over its levels, each sample with
/// its share of the level of detail; and where a job's samples go. Internal to the surface
/// sampling (surface_samples.cpp plans the jobs and streams them).

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/geometry/footprint.hpp"
#include "mesh/raster/raster.hpp"
#include "splat/forward/face_chart.hpp"
#include "splat/forward/face_levels.hpp"
#include "splat/forward/level_of_detail.hpp"
#include "splat/forward/surface_samples.hpp"
#include "splat/scene/surface_point.hpp"

namespace splat::sampling {

// Where a job's samples go: its share of the wave's one buffer, sized to the job's expected
// samples (for the pyramid's jobs, whose samples are not known ahead, an estimate), and past
// that a vector of its own.
struct JobSamples {
  Splat* share = nullptr;
  size_t capacity = 0, size = 0;
  SplatList* overflow = nullptr;
  void push_back(const Splat& s) {
    if (size < capacity)
      share[size++] = s;
    else
      overflow->push_back(s);
  }
};

// A job of the sampling: a run of small faces, or a band of rows of one large face, in output order.
struct Job {
  size_t object, first_face, end_face;
  int row0 = INT_MIN, row1 = INT_MAX;  ///< rows at the object's band level, for a band of one face
  bool first_band = true;              ///< the band that stores the face's map
  bool last_band = true;               ///< the band that takes coarser rows past the face's last
  double samples = 0;                  ///< level-0 texel area of its faces sampled at level 0
  double rows = 0;                     ///< level-0 texel rows of those faces: the edges' slack
  bool lod = false;                    ///< has faces sampled from coarser levels too (start > 0)
  double lod_samples = 0;              ///< those faces' texels at their finest levels, and a row more
};

// One face of one object: its corners in world space and in level-0 texels, the affine map
// p(u) = p0 + T (u - u0) between them, and its triangle on each level's lattice.
struct FaceSampler {
  FaceSampler(const Camera& camera, const SceneObject& object, const SampleOptions& options, JobSamples& out,
              SampleCounts& counts, bool cull_back_faces, bool inside_out)
      : camera(camera),
        object(object),
        texture(object.texture),
        mesh(object.mesh),
        options(options),
        k(camera.k()),
        out(out),
        counts(counts),
        cull_back_faces(cull_back_faces),
        inside_out(inside_out),
        mean(mean_level(object.texture)) {}

  // Sets the sampler to face f of an object sampled at levels up to `levels`, walked from
  // level `start` down to `finest` (face_levels), with a lattice for each of those (made when
  // first looked at: a band of a large face looks at few of them); false if the face covers no
  // texels (a degenerate chart triangle). plane is left -1 (no face map yet).
  bool start_face(size_t f, int levels, int start, int finest_level, uint8_t open_edges = 7) {
    open = open_edges;
    face = f, plane = -1, top = levels, finest = finest_level, start_level = std::max(start, finest_level);
    level0_only = face_chart(object, camera, f, u, &tangent).single;
    for (int c = 0; c < 3; ++c) p[c] = mesh.corner(f, c);
    Mat2 du;
    du << u[1] - u[0], u[2] - u[0];
    if (!(std::abs(du.determinant()) > 1e-12)) return false;
    du_inv = du.inverse();
    orientation = du.determinant();
    for (int e = 0; e < 3; ++e) {  // inward unit normals of the edges, in texture space
      const Vec2 d = u[(e + 1) % 3] - u[e];
      edge_normal[e] = Vec2(-d.y(), d.x()) * (orientation > 0 ? 1 : -1) / std::max(d.norm(), 1e-300);
    }
    face_normal = (p[1] - p[0]).cross(p[2] - p[0]) * (inside_out ? -1.0 : 1.0);
    bounds_frame();
    u_min = u[0].cwiseMin(u[1]).cwiseMin(u[2]);
    u_max = u[0].cwiseMax(u[1]).cwiseMax(u[2]);
    front_part_box();
    lattice.assign(std::max(start, finest) - finest + 1, std::nullopt);
    return true;
  }

  // The face's triangle on the lattice of `level`.
  const LatticeTriangle& lattice_at(int level) {
    std::optional<LatticeTriangle>& l = lattice[level - finest];
    if (!l) {
      const double scale = std::ldexp(1.0, -level);
      l.emplace(u[0] * scale, u[1] * scale, u[2] * scale);
    }
    return *l;
  }

  const Camera& camera;
  const SceneObject& object;
  const Texture& texture;
  const TriangleMesh& mesh;
  const SampleOptions& options;
  size_t face = 0;
  int32_t plane = -1;        ///< face map index, -1: none
  int top = 0;               ///< the coarsest level sampled
  int finest = 0;            ///< the finest level walked, negative where the face is magnified
  int start_level = 0;       ///< the coarsest level walked
  bool level0_only = false;  ///< a uniform face on its chart scaled to the screen (OwnChart)
  Vec3 p[3], face_normal;
  Vec2 u[3], u_min, u_max;
  Vec2 front_min, front_max;  ///< the box of the face's part in front of the near plane (empty: none)
  Mat2 du_inv;
  Vec2 edge_normal[3];     ///< inward unit normals of the edges u[e] -> u[e + 1]
  uint8_t open = 7;        ///< the edges that bound the magnified band (open_edges)
  double orientation = 0;  ///< det [u1 - u0, u2 - u0]: which side of each edge is inside
  Eigen::Matrix<double, 3, 2> tangent;
  std::vector<std::optional<LatticeTriangle>> lattice;  ///< per level from `finest` up (lattice_at)
  Mat3 k;
  JobSamples& out;
  SampleCounts& counts;
  bool cull_back_faces = true;  ///< only on closed meshes: an open one shows its back (inside)
  bool inside_out = false;      ///< a closed mesh wound inwards: its faces' fronts face in
  double mean = 1e9;            ///< mean_level of the texture

  enum class Place { behind, off_screen, straddles_near, in_view };

  // A corner (i, j) of the lattice of squares of size `texel` (level-0 units), on the face's
  // plane: whether it lies in front of the near plane, and if so where it lands on screen.
  struct Corner {
    bool in_front = false;
    double x = 0, y = 0;
    Vec3 pc = Vec3::Zero();  ///< camera space
  };
  Corner corner(int i, int j, double texel) const {
    const Vec2 uc(i * texel, j * texel);
    const Vec3 pc = camera.to_camera(p[0] + tangent * (uc - u[0]));
    if (!(-pc.z() >= camera.spec().near)) return {false, 0, 0, pc};
    const Vec3 h = k * pc;
    return {true, h.x() / h.z(), h.y() / h.z(), pc};
  }

  // A box on screen, in pixels.
  struct ScreenBox {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    void add(double x, double y) {
      x0 = std::min(x0, x), x1 = std::max(x1, x);
      y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
    double extent() const { return std::max({x1 - x0, y1 - y0, 1.0}); }
  };

  // Whether a box grown by `margin` pixels meets the view.
  bool reaches_view(const ScreenBox& b, double margin) const {
    return !(b.x1 < -margin || b.y1 < -margin || b.x0 > camera.width() + margin ||
             b.y0 > camera.height() + margin);
  }

  // The reach of the splats of a square (and of every square inside it) whose points land in
  // box b: a splat spans about the square's own extent on screen times the kernel's reach.
  double splat_reach(const ScreenBox& b) const { return options.kernel_reach * b.extent() + 2; }

  // The vertices of the part in front of the near plane of the square with corners c, in
  // camera space: its corners in front and its edges' crossings of the near plane, in order.
  template <class Fn>
  void for_each_front_vertex(const Corner (&c)[4], Fn&& add) const {
    const double near = camera.spec().near;
    constexpr int kRing[4] = {0, 1, 3, 2};  // the corners (i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)
    for (int e = 0; e < 4; ++e) {
      const Corner &a = c[kRing[e]], &b = c[kRing[(e + 1) % 4]];
      if (a.in_front) add(a.pc);
      if (a.in_front != b.in_front) {
        const double t = (-near - a.pc.z()) / (b.pc.z() - a.pc.z());
        add(a.pc + t * (b.pc - a.pc));
      }
    }
  }

  // The screen box of the part in front of the near plane of a square across it (a convex
  // polygon in front of the camera projects to the hull of its vertices').
  ScreenBox front_part(const Corner (&c)[4]) const {
    ScreenBox b;
    for_each_front_vertex(c, [&](const Vec3& pc) {
      const Vec3 h = k * pc;
      b.add(h.x() / h.z(), h.y() / h.z());
    });
    return b;
  }

  // Bounds of the level share() takes (raw_level, bounded to the levels walked) over the part
  // in front of the near plane of the square with corners c. At a point p at depth d, distance
  // r = |p - eye|, of a plane at distance h from the eye, pi's derivative stretches a direction
  // across the ray by f / d to f r / d^2 and one along it not at all, and a unit direction of
  // the plane keeps h / r to 1 of its length across the ray, with one across the ray in the
  // plane. So A = D pi T has sigma_min(A) in [f_lo sigma_min(T) h / (d r), f_hi sigma_max(T) h / d^2]
  // and sigma_max(A) in [f_lo sigma_min(T) / d, f_hi sigma_max(T) r / d^2], the footprint's
  // scales are their reciprocals, and the level rises with both (level_of_detail.hpp). Depth
  // and distance take their extremes at a vertex of the part: its corners in front and its
  // edges' crossings of the near plane.
  struct LevelBounds {
    double lo, hi;
  };
  LevelBounds level_bounds(const Corner (&c)[4]) const {
    auto walked = [&](double level) { return std::clamp(level, double(finest), double(start_level)); };
    if (level0_only) return {walked(0), walked(0)};
    double d_lo = 1e300, d_hi = 0, r_hi = 0;
    for_each_front_vertex(c, [&](const Vec3& pc) {
      d_lo = std::min(d_lo, -pc.z()), d_hi = std::max(d_hi, -pc.z()), r_hi = std::max(r_hi, pc.norm());
    });
    const LevelBounds none{double(finest), double(start_level)};
    if (!(d_lo > 0) || !(r_hi < 1e300) || !(frame.f_lo > 0) || !(frame.t_lo > 0)) return none;
    const FootprintScales hi{d_hi * r_hi / (frame.f_lo * frame.t_lo * frame.h),
                             d_hi / (frame.f_lo * frame.t_lo)};
    const double s2 = d_lo * d_lo / (r_hi * frame.f_hi * frame.t_hi);
    const FootprintScales lo{std::max(s2, d_lo * d_lo / (frame.f_hi * frame.t_hi * frame.h)), s2};
    // footprint_of() takes a |det A| of at most 1e-12 for singular, and gives such a point the
    // face's start level: where the least |det A| = sigma_min sigma_max may be that small (tiny
    // texels far away), the level is bounded by the start level only.
    const double det_lo =
        frame.f_lo * frame.t_lo * frame.h / (d_hi * r_hi) * (frame.f_lo * frame.t_lo / d_hi);
    const bool uniform = texture.is_uniform();
    const double l_lo = sample_level(lo, options.lod_footprint, uniform, mean),
                 l_hi = sample_level({std::max(hi.s1, hi.s2), hi.s2}, options.lod_footprint, uniform, mean);
    // raw_level lies between sample_level and 0 where the texture is magnified.
    return {std::isfinite(l_lo) ? walked(l_lo) : none.lo,
            std::isnan(l_hi) || !(det_lo > 2e-12) ? none.hi : walked(std::max(l_hi, 0.0))};
  }

  // The scales level_bounds() takes from the face and camera: the focal lengths' range, the
  // tangent frame's singular values, the eye's distance to the face's plane.
  struct BoundsFrame {
    double f_lo = 0, f_hi = 0, t_lo = 0, t_hi = 0, h = 0;
  } frame;
  void bounds_frame() {
    frame.f_lo = std::min(std::abs(camera.focal()), std::abs(camera.focal_x()));
    frame.f_hi = std::max(std::abs(camera.focal()), std::abs(camera.focal_x()));
    // T^T T's eigenvalues; the smaller as det / the larger, without cancellation.
    const Mat2 g = tangent.transpose() * tangent;
    const double half = g.trace() / 2,
                 larger = half + std::sqrt(std::max(0.0, half * half - g.determinant()));
    frame.t_hi = std::sqrt(larger);
    frame.t_lo = larger > 0 ? std::sqrt(std::max(0.0, g.determinant() / larger)) : 0;
    frame.h = std::abs(face_normal.normalized().dot(camera.spec().eye - p[0]));
  }

  // Where a texel square lies, from its corners (i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1):
  // wholly behind the near plane, wholly off screen by more than any splat of it could reach
  // (of its part in front, for a square across the near plane), across the near plane, or
  // possibly in view.
  Place place(const Corner (&c)[4]) const {
    int behind = 0;
    ScreenBox b;
    for (const Corner& q : c) {
      if (!q.in_front) {
        ++behind;
        continue;
      }
      b.add(q.x, q.y);
    }
    if (behind == 4) return Place::behind;
    if (behind > 0) {
      // Every part of the square in front of the plane, and so every square inside it that
      // place() would call in view, lands in its front part's box.
      const ScreenBox front = front_part(c);
      return reaches_view(front, splat_reach(front)) ? Place::straddles_near : Place::off_screen;
    }
    return reaches_view(b, splat_reach(b)) ? Place::in_view : Place::off_screen;
  }

  // The level-0 footprint J = (D pi T)^-1 at texture point uc (in front of the camera).
  FootprintScales minification_at(const Vec2& uc) const {
    return minification(camera, p[0] + tangent * (uc - u[0]), tangent);
  }

  // The level at texture point uc with level-0 footprint f. A magnified texel whose kernel's
  // support (its reconstruction reach R, in texels) lies inside its own face needs no finer
  // level: there the face's map is exact, and the level-0 lattice of kernels is backward's own
  // reconstruction at every pixel (the same sum of the same texels' weights). The magnified levels are for
  // the band within the kernel's reach of a face's edges, where a silhouette, a border or the next face's
  // plane begins (a curved mesh's facets: all of them); from R to 2 R texels inside, the level runs back to
  // 0, so the shares stay continuous.
  double raw_level(const FootprintScales& f, const Vec2& uc) const {
    if (level0_only) return 0;
    const double level = sample_level(f, options.lod_footprint, texture.is_uniform(), mean);
    if (!(level < 0) || texture.is_uniform()) return level;
    const double reach = options.reconstruction_reach;
    const double inside = std::clamp((edge_distance(uc) - reach) / reach, 0.0, 1.0);
    return level * (1 - inside);
  }

  // The distance of texture point uc to the nearest of the face's edges, in level-0 texels.
  double edge_distance(const Vec2& uc) const {
    double d = 1e300;
    for (int e = 0; e < 3; ++e)
      if (open & (1 << e)) d = std::min(d, edge_normal[e].dot(uc - u[e]));
    return d;
  }

  // The share of level `level` at continuous level lambda: the tent of trilinear MIP mapping,
  // 1 - |lambda - level| with lambda bounded to the levels walked, [finest, start], so at every
  // point the shares of the two bracketing levels sum to 1, and each level's lattice of
  // kernels, a partition of unity on its own, carries its share of the weight (docs/forward.md).
  double share(int level, double lambda) const {
    lambda =
        std::clamp(std::isnan(lambda) ? double(start_level) : lambda, double(finest), double(start_level));
    return std::max(0.0, 1 - std::abs(lambda - level));
  }

  // True if the texel square [i, i+1) x [j, j+1) of size `texel` (level-0 units) may hold
  // covered centers: it meets the triangle's bounding box and no edge separates it.
  bool may_overlap(int i, int j, double texel) const {
    const double x0 = i * texel, y0 = j * texel, x1 = x0 + texel, y1 = y0 + texel;
    if (x1 < u_min.x() || y1 < u_min.y() || x0 > u_max.x() || y0 > u_max.y()) return false;
    for (int e = 0; e < 3; ++e) {
      const Vec2 a = u[e], b = u[(e + 1) % 3];
      auto side = [&](double x, double y) {
        return ((b - a).x() * (y - a.y()) - (b - a).y() * (x - a.x())) * orientation;
      };
      if (side(x0, y0) < 0 && side(x1, y0) < 0 && side(x0, y1) < 0 && side(x1, y1) < 0) return false;
    }
    return true;
  }

  // The level-0 lattice cells [i0, i1) x [j0, j1) that may hold the face's texel centers in
  // the band of rows [row0, row1).
  struct Cells {
    int i0, j0, i1, j1;
  };
  Cells level0_cells(int row0, int row1) const {
    return {static_cast<int>(std::floor(u_min.x())) - 1,
            std::max(row0, static_cast<int>(std::floor(u_min.y())) - 1),
            static_cast<int>(std::ceil(u_max.x())) + 1,
            std::min(row1, static_cast<int>(std::ceil(u_max.y())) + 1)};
  }

  // A turned-away face at level 0: its texels are counted as emit() would count them (made, by
  // level, then outside the texture or back-facing) without being sampled. On a closed mesh most
  // texels seen from outside lie on faces turned away, so this is most of emit()'s calls saved.
  void count_turned_away(int row0, int row1) {
    const Cells c = level0_cells(row0, row1);
    const uint64_t made = count_covered_pixels_in(u[0], u[1], u[2], c.i0, c.j0, c.i1, c.j1);
    // Only border addressing has texel centers outside the texture: those past its edges, along
    // the axes it addresses so.
    const Addressing& a = texture.address();
    const uint64_t inside =
        !a.any(Address::border)
            ? made
            : count_covered_pixels_in(u[0], u[1], u[2], a.s == Address::border ? std::max(c.i0, 0) : c.i0,
                                      a.t == Address::border ? std::max(c.j0, 0) : c.j0,
                                      a.s == Address::border ? std::min(c.i1, texture.width()) : c.i1,
                                      a.t == Address::border ? std::min(c.j1, texture.height()) : c.j1);
    counts.made += made, counts.by_level[0] += made;
    counts.outside_texture += made - inside, counts.back_facing += inside;
  }

  // How far past a level the walk still looks at its children: the level varies across a
  // square, and a child whose own level is below the square's has a share there.
  static constexpr double kDescendMargin = 0.5;

  // The square (i, j) of level `level`, with its corners (place()): its sample with its share
  // of the level of detail, then, if `descend`, its children where the finer level has a share.
  void visit(int level, int i, int j, const Corner (&c)[4], bool descend) {
    const double texel = std::ldexp(1.0, level);
    const Place where = place(c);
    if (where == Place::behind || where == Place::off_screen) {
      ++(where == Place::behind ? counts.skipped_behind : counts.skipped_off_screen);
      return;
    }
    const Vec2 center((i + 0.5) * texel, (j + 0.5) * texel);
    const double lambda = raw_level(minification_at(center), center);
    const double t = share(level, lambda);
    if (t > 0 && lattice_at(level).covers(i, j)) emit(level, i, j, center, texel, t);
    if (!descend || level == finest) return;
    // Across the near plane the square's level says nothing of its parts: refined down to
    // level 0 always (place() has culled it where its part in front cannot reach the view), and
    // past it (the magnified levels, where a line across a face has 4096 squares a texel at the
    // finest) only where that part is within a kernel of the view and its center's level asks
    // for it.
    const bool refine = where == Place::straddles_near
                            ? level > 0 || (reaches_view(front_part(c), options.kernel_reach + 2) &&
                                            !(lambda >= level + kDescendMargin))
                            : !(lambda >= level + kDescendMargin);
    if (!refine) return;
    // The children's corners are a 3 x 3 grid whose outer four are this square's: each is
    // projected once (the same point in the same arithmetic: (2 i) (texel / 2) = i texel),
    // not once for every child that shares it, which made place() a tenth of plane-checker's
    // forward render.
    Corner grid[3][3];
    bool known[3][3] = {};
    grid[0][0] = c[0], grid[2][0] = c[1], grid[0][2] = c[2], grid[2][2] = c[3];
    known[0][0] = known[2][0] = known[0][2] = known[2][2] = true;
    auto at = [&](int a, int b) -> const Corner& {
      if (!known[a][b]) grid[a][b] = corner(2 * i + a, 2 * j + b, texel / 2), known[a][b] = true;
      return grid[a][b];
    };
    // Children of level 0 wholly past the magnified band (raw_level: the level is exactly 0
    // there) are leaves, as where the face is not magnified at all.
    const int leaves =
        level == finest + 1 || (level == 1 && finest < 0 && past_band(center, texel)) ? level - 1 : INT_MIN;
    for (int dj = 0; dj < 2; ++dj)
      for (int di = 0; di < 2; ++di)
        if (leaves != INT_MIN)
          leaf(leaves, 2 * i + di, 2 * j + dj);
        else if (may_overlap(2 * i + di, 2 * j + dj, texel / 2)) {
          const Corner child[4] = {at(di, dj), at(di + 1, dj), at(di, dj + 1), at(di + 1, dj + 1)};
          visit(level - 1, 2 * i + di, 2 * j + dj, child, true);
        }
  }

  // A sample's place: barycentrics (1 - a - b, a, b), affine in texture space, its world and
  // camera points, and (if `projected`) A = D pi T in pixels per texel of its level.
  struct SamplePoint {
    Vec3 lambda, pw, pc;
    Mat2 a;
    bool projected = false;
  };
  SamplePoint sample_point(const Vec2& center) const {
    SamplePoint x;
    const Vec2 ab = du_inv * (center - u[0]);
    x.lambda = Vec3(1 - ab.x() - ab.y(), ab.x(), ab.y());
    x.pw = x.lambda[0] * p[0] + x.lambda[1] * p[1] + x.lambda[2] * p[2];
    x.pc = camera.to_camera(x.pw);
    return x;
  }

  // A texel of `level`, the walk's finest there: it has no children, so only a covered one is looked
  // at (its corners are not projected, as place() would), one behind the near plane is skipped,
  // and its share comes from the A its sample needs anyway.
  void leaf(int level, int i, int j) {
    if (!lattice_at(level).covers(i, j)) return;
    const double texel = std::ldexp(1.0, level);
    const Vec2 center((i + 0.5) * texel, (j + 0.5) * texel);
    SamplePoint x = sample_point(center);
    if (!(-x.pc.z() >= camera.spec().near)) {
      ++counts.skipped_behind;
      return;
    }
    const Mat2 a0 = camera.projection_jacobian_at(x.pc) * tangent;  // pixels per level-0 texel
    x.a = a0 * texel;
    x.projected = true;
    const double t = share(level, raw_level(footprint_of(a0), center));
    if (t > 0) emit(level, i, j, center, texel, t, &x);
  }

  // Whether the square of size `texel` about `center` lies wholly where the magnified band has
  // run back to level 0 (raw_level), with a texel to spare. A uniform texture has no band: its
  // level is the footprint's everywhere, below 0 inside a face whose own chart (scaled at one
  // point) is magnified elsewhere by its perspective.
  bool past_band(const Vec2& center, double texel) const {
    return !texture.is_uniform() && edge_distance(center) >= 2 * options.reconstruction_reach + texel;
  }

  void emit(int level, int i, int j, const Vec2& center, double texel, double share = 1,
            const SamplePoint* known = nullptr) {
    ++counts.made;
    counts.count_level(level);
    Rgba color;
    if (!texel_color(level, i, j, center, color)) {  // border addressing: there is no texel here
      ++counts.outside_texture;
      return;
    }
    const SamplePoint x = known ? *known : sample_point(center);
    const Vec3 &lambda = x.lambda, &pw = x.pw, &pc = x.pc;
    if (-pc.z() < camera.spec().near) {
      ++counts.behind;
      return;
    }
    if (cull_back_faces && face_normal.dot(camera.spec().eye - pw) <= 0) {
      ++counts.back_facing;
      return;
    }
    const Mat2 a = x.projected ? x.a : Mat2(camera.projection_jacobian_at(pc) * tangent * texel);
    if (!(std::abs(a.determinant()) > 1e-12) || !a.allFinite()) {
      ++counts.degenerate;
      return;
    }
    bool clamped = false;
    // The filter's budget, or for a share of the level of detail kLodBudget's.
    const double budget =
        options.max_footprint * ((top > 0 || finest < 0) && (level != 0 || share < 1) ? kLodBudget : 1);
    Mat2 jac = clamp_footprint(a.inverse(), budget, &clamped);
    if (level < 0) jac = magnified_jacobian(jac, texel);
    counts.footprint_caps += clamped;
    const Vec3 h = k * pc;
    if (mesh.has_colors())  // the texture's colour times the vertex colour there (surface_point.hpp)
      color = vertex_colored(color, lambda[0] * mesh.colors[face][0] + lambda[1] * mesh.colors[face][1] +
                                        lambda[2] * mesh.colors[face][2]);
    Vec3 n = lambda[0] * mesh.normals[face][0] + lambda[1] * mesh.normals[face][1] +
             lambda[2] * mesh.normals[face][2];
    n = n.norm() > 0 ? Vec3(n.normalized()) : Vec3(face_normal.normalized());
    Splat s{};
    s.x = static_cast<float>(h.x() / h.z()), s.y = static_cast<float>(h.y() / h.z());
    s.j11 = static_cast<float>(jac(0, 0)), s.j12 = static_cast<float>(jac(0, 1));
    s.j21 = static_cast<float>(jac(1, 0)), s.j22 = static_cast<float>(jac(1, 1));
    s.color = color;
    s.nx = static_cast<float>(n.x()), s.ny = static_cast<float>(n.y()), s.nz = static_cast<float>(n.z());
    s.face = plane;
    s.u = static_cast<float>(i + 0.5), s.v = static_cast<float>(j + 0.5);
    s.texel = static_cast<float>(texel);
    s.share = static_cast<float>(share);
    out.push_back(s);
  }

  // The color of texel (i, j) of `level`, centered at `center` (level-0 texels): the pyramid's
  // texel at levels 0 and up (past the top, the one value every texel there has: sample_levels),
  // the texture reconstructed at the center on the magnified levels; false where border
  // addressing has no texel.
  bool texel_color(int level, int i, int j, const Vec2& center, Rgba& color) const {
    const Addressing& address = texture.address();
    if (level < 0) {
      if (address.any(Address::border) &&
          (resolve_index(static_cast<int>(std::floor(center.x())), texture.width(), address.s) < 0 ||
           resolve_index(static_cast<int>(std::floor(center.y())), texture.height(), address.t) < 0))
        return false;
      if (options.reconstruction) {
        color = options.reconstruction->at(texture, center);
        return true;
      }
      // Without a reconstruction, the texel that holds the point (nearest-texel magnification).
      const TextureLevel& l0 = texture.level(0);
      const int ri = resolve_index(static_cast<int>(std::floor(center.x())), l0.width, address.s),
                rj = resolve_index(static_cast<int>(std::floor(center.y())), l0.height, address.t);
      if (ri < 0 || rj < 0) return false;
      color = l0.at(ri, rj);
      return true;
    }
    if (texture.is_uniform() && !address.any(Address::border)) {
      color = texture.level(0).at(0, 0);
      return true;
    }
    const TextureLevel& tl = texture.level(std::min(level, texture.level_count() - 1));
    const int ri = resolve_index(i, tl.width, address.s), rj = resolve_index(j, tl.height, address.t);
    if (ri < 0 || rj < 0) return false;
    color = tl.at(ri, rj);
    return true;
  }

  // The job's band of rows of the face at level `band` (INT_MIN, INT_MAX: all of it). Without a
  // pyramid, or where the face lies wholly at level 0 (face_levels), one sample per covered
  // texel, rasterized by scanlines. Else each level's texels in the band, from the face's start
  // level down: a level above the band's belongs to the band that holds its first row, and its
  // texels are each looked at once, without descent; the band level's squares (or the finest
  // level's, if coarser) are walked down to the finest level where the finer levels have a share.
  void run(int start, int band, const Job& job) {
    const int row0 = job.row0, row1 = job.row1;
    const bool whole = row0 == INT_MIN;
    if (start == 0 && finest == 0) {
      const Cells c =
          whole ? level0_cells(INT_MIN, INT_MAX) : level0_cells(row0 * (1 << band), row1 * (1 << band));
      for_each_covered_pixel_in(u[0], u[1], u[2], c.i0, c.j0, c.i1, c.j1,
                                [&](int i, int j) { emit(0, i, j, Vec2(i + 0.5, j + 0.5), 1.0); });
      return;
    }
    // A face wholly behind the near plane has no square in front: its walk would visit every
    // square of the band level in its box, each found behind (a model in centimetres beside the
    // camera: billions of them).
    if (!(front_min.x() <= front_max.x())) {
      ++counts.skipped_behind;
      return;
    }
    const int walked = std::max(std::min(start, band), finest);
    for (int level = start; level > walked; --level) squares(level, band, job, false);
    squares(walked, band, job, true);
  }

  // front_min, front_max: the chart's box of the triangle cut at the near plane (its corners in
  // front and its edges' crossings), where every texel in front lies. The squares walked are
  // those that meet it: a face across the near plane beside the camera runs on far behind it,
  // where each square of its box would be visited to be found behind.
  void front_part_box() {
    front_min = Vec2(1e300, 1e300), front_max = Vec2(-1e300, -1e300);
    const double near = camera.spec().near;
    double depth[3];
    for (int c = 0; c < 3; ++c) depth[c] = -camera.to_camera(p[c]).z() - near;
    auto add = [&](const Vec2& x) { front_min = front_min.cwiseMin(x), front_max = front_max.cwiseMax(x); };
    for (int c = 0; c < 3; ++c) {
      const int d = (c + 1) % 3;
      if (depth[c] >= 0) add(u[c]);
      if ((depth[c] >= 0) != (depth[d] >= 0)) add(u[c] + (u[d] - u[c]) * (depth[c] / (depth[c] - depth[d])));
    }
  }

  // The squares of `level` in the job's band of rows at level `band` (all of them for a whole
  // face), visited with or without descent. A coarser level's row belongs to the band that
  // holds its first row (the face's first or last band if that lies before or past them all).
  void squares(int level, int band, const Job& job, bool descend) {
    const double size = std::ldexp(1.0, level);
    int j0 = static_cast<int>(std::floor(u_min.y() / size)),
        j1 = static_cast<int>(std::floor(u_max.y() / size));
    if (job.row0 != INT_MIN) {
      // A finer level's rows [r0 2^k, r1 2^k) with k = band - level; a coarser level's rows j
      // whose first band row j 2^-k lies in [r0, r1): j in [ceil(r0 2^k), ceil(r1 2^k)).
      const int64_t lo = level >= band ? ceil_div(job.row0, int64_t{1} << (level - band))
                                       : int64_t{job.row0} * (int64_t{1} << (band - level));
      const int64_t hi = level >= band ? ceil_div(job.row1, int64_t{1} << (level - band))
                                       : int64_t{job.row1} * (int64_t{1} << (band - level));
      if (!(level > band && job.first_band)) j0 = static_cast<int>(std::max<int64_t>(j0, lo));
      if (!(level > band && job.last_band)) j1 = static_cast<int>(std::min<int64_t>(j1, hi - 1));
    }
    j0 = std::max(j0, static_cast<int>(std::floor(front_min.y() / size)));
    j1 = std::min(j1, static_cast<int>(std::floor(front_max.y() / size)));
    const int i0 = std::max(static_cast<int>(std::floor(u_min.x() / size)),
                            static_cast<int>(std::floor(front_min.x() / size))),
              i1 = std::min(static_cast<int>(std::floor(u_max.x() / size)),
                            static_cast<int>(std::floor(front_max.x() / size)));
    // The blocks of kBlock x kBlock squares that may hold a square visit() would not skip, found
    // from blocks holding the whole range down (cull_blocks); then the squares of those blocks,
    // row by row in the order of the whole range, so the samples come in the same order. A large
    // face's band is otherwise walked square by square: a ground plane across the near plane
    // beside the camera is a hundred million squares at the band level, nearly all behind or
    // off screen.
    if (i0 > i1 || j0 > j1) return;
    int n = kBlock;
    while (n < (1 << 29) && (n < i1 - i0 + 1 || n < j1 - j0 + 1)) n *= 2;
    const Range r{i0, j0, i1, j1};
    kept.clear();
    for (int bj = floor_div(j0, n); bj <= floor_div(j1, n); ++bj)
      for (int bi = floor_div(i0, n); bi <= floor_div(i1, n); ++bi)
        cull_blocks(level, bi * n, bj * n, n, r, descend);
    std::sort(kept.begin(), kept.end(), [](const Eigen::Vector2i& x, const Eigen::Vector2i& y) {
      return x.y() != y.y() ? x.y() < y.y() : x.x() < y.x();
    });
    for (size_t k = 0; k < kept.size();) {
      size_t e = k;  // the row of blocks [k, e)
      while (e < kept.size() && kept[e].y() == kept[k].y()) ++e;
      const int b = kept[k].y();
      for (int j = std::max(r.j0, b); j <= std::min(r.j1, b + kBlock - 1); ++j)
        for (size_t q = k; q < e; ++q)
          for (int i = std::max(r.i0, kept[q].x()); i <= std::min(r.i1, kept[q].x() + kBlock - 1); ++i)
            if (may_overlap(i, j, size)) {
              const Corner c[4] = {corner(i, j, size), corner(i + 1, j, size), corner(i, j + 1, size),
                                   corner(i + 1, j + 1, size)};
              visit(level, i, j, c, descend);
            }
      k = e;
    }
  }

  struct Range {
    int i0, j0, i1, j1;  ///< squares [i0, i1] x [j0, j1]
  };
  std::vector<Eigen::Vector2i> kept;  ///< squares() blocks' first squares (i, j)

  // The block of squares [a, a + n) x [b, b + n) (n a power of 2, a and b multiples of n) culled
  // whole, or cut in four, down to blocks of kBlock kept: one wholly behind the near plane or off
  // screen by more than its own reach (place(): a square's reach is at most its block's) has no
  // square that visit() would not skip, nor has one where the level has no share and (for a
  // level walked down) all points are coarser (level_bounds).
  void cull_blocks(int level, int a, int b, int n, const Range& r, bool descend) {
    const double size = std::ldexp(1.0, level);
    if (a > r.i1 || b > r.j1 || a + n - 1 < r.i0 || b + n - 1 < r.j0) return;
    if (!may_overlap(floor_div(a, n), floor_div(b, n), size * n)) return;
    const Corner c[4] = {corner(a, b, size), corner(a + n, b, size), corner(a, b + n, size),
                         corner(a + n, b + n, size)};
    const Place where = place(c);
    if (where == Place::behind || where == Place::off_screen) {
      ++(where == Place::behind ? counts.skipped_behind : counts.skipped_off_screen);
      return;
    }
    // A level has nothing to sample where it has no share, and nothing to refine where its
    // level is coarser by a whole level: a face's levels are each looked at over the whole face
    // (the walked level down to its squares), and each shares only a band of depths.
    const LevelBounds lb = level_bounds(c);
    if (lb.lo >= level + 1 || (!descend && lb.hi <= level - 1)) {
      ++counts.skipped_no_share;
      return;
    }
    if (n == kBlock) {
      kept.emplace_back(a, b);
      return;
    }
    const int h = n / 2;
    for (int dj = 0; dj < 2; ++dj)
      for (int di = 0; di < 2; ++di) cull_blocks(level, a + di * h, b + dj * h, h, r, descend);
  }

  static constexpr int kBlock = 16;
  static int floor_div(int a, int b) {  // b > 0
    return a >= 0 ? a / b : -((-a + b - 1) / b);
  }

  static int64_t ceil_div(int64_t a, int64_t b) {  // b > 0
    return a >= 0 ? (a + b - 1) / b : -((-a) / b);
  }
};

}  // namespace splat::sampling
