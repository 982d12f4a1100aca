#include "splat/forward/surface_samples.hpp"

#include <algorithm>
#include <atomic>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string_view>
#include <tuple>

#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include "core/base/error.hpp"
#include "core/base/parallel.hpp"
#include "core/base/progress.hpp"
#include "core/geometry/footprint.hpp"
#include "core/geometry/polygon.hpp"
#include "mesh/raster.hpp"
#include "splat/forward/level_of_detail.hpp"
#include "splat/scene/surface_point.hpp"

namespace splat {

namespace {

// Where a job's samples go: its share of the wave's one buffer, sized to the job's expected
// samples, and past that a vector of its own (the pyramid's jobs, whose samples are not
// known ahead, use only the vector).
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
};

// True if a face with world corners p is turned away from the eye and wholly in front of the
// near plane, with a margin: on a closed mesh every sample emit() would make of it is then culled
// as back-facing. n . (eye - x) is the same at every point x of the face's plane (n is normal to
// it), so the corners' values differ from a sample's only by rounding; the margin is far above
// that, and a face within it (near edge-on, or at the near plane) is left to the per-sample tests.
// A mesh wound inside out (inward_wound) has its faces' fronts on the other side.
bool turned_away(const Camera& camera, const Vec3 (&p)[3], bool inside_out) {
  const Vec3 n = (p[1] - p[0]).cross(p[2] - p[0]) * (inside_out ? -1.0 : 1.0);
  const Vec3& eye = camera.spec().eye;
  double reach = eye.norm();
  for (const Vec3& c : p) reach = std::max(reach, c.norm());
  const double margin = 1e-9 * n.norm() * reach;
  for (const Vec3& c : p)
    if (!(n.dot(eye - c) < -margin) || !(-camera.to_camera(c).z() > camera.spec().near * (1 + 1e-9)))
      return false;
  return true;
}

// Whether a texture's faces take a chart of their own: a uniform texture under clamp or wrap
// has its one value at every point, so where its UVs put a face does not matter, and any
// affine chart of the face samples it alike. Neither UVs spanning thousands of repeats nor
// degenerate ones (every corner at one UV, as a constant material's may be) then change the
// samples.
bool own_chart(const Texture& texture) {
  return texture.is_uniform() && !texture.address().any(Address::border);
}

// Whether the texture repeats along both axes (wrap or mirror): then a pyramid's top of one texel
// holds the value of every texel of every coarser level too.
bool repeats(const Texture& texture) {
  auto r = [](Address a) { return a == Address::wrap || a == Address::mirror; };
  return r(texture.address().s) && r(texture.address().t);
}

// A uniform face's chart: the world plane of the two axes its normal leans least on
// (triplanar), each axis scaled by the power of two nearest the geometric mean of the pixels a
// world unit at its corners, so a texel spans about a pixel along it. Where that varies by at
// most 2 times over the face its level-0 lattice is about one sample a covered pixel (`single`,
// sampled by rows where the face lies within the view grown by 64 px, `in_view`, else walked
// with its squares off screen culled), also on a grazing face, where square cells would be
// foreshortened to several a pixel. Coplanar faces whose scales round alike share one lattice
// and one map of their plane, so their weights agree across their edges, as a chart of each
// face's own (its screen image, say) would not: two affine maps of one plane differ off their
// common edge. A face across the near plane keeps 1024 texels a world unit, and one whose scale
// varies more takes the level of detail on its scaled chart (uniform_level), so the far part of
// a face to the horizon is not sampled at its near part's density.
struct OwnChart {
  int a = 0, b = 2;        ///< the world axes kept
  Vec2 scale{1024, 1024};  ///< texels a world unit along each
  bool scaled = false;     ///< scaled to the screen (every corner in front)
  bool single = false;     ///< its texels' images vary by at most 2 times: level 0 alone
  bool in_view = false;    ///< and within the view: sampled by rows
  int extent = 0;          ///< the level of one square holding the face (a walk's start)
};
OwnChart own_chart_of(const TriangleMesh& mesh, const Camera& camera, size_t f) {
  const Vec3 p[3] = {mesh.corner(f, 0), mesh.corner(f, 1), mesh.corner(f, 2)};
  const Vec3 n = (p[1] - p[0]).cross(p[2] - p[0]).cwiseAbs();
  const int drop = n.x() >= n.y() && n.x() >= n.z() ? 0 : n.y() >= n.z() ? 1 : 2;
  OwnChart c;
  c.a = drop == 0 ? 1 : 0, c.b = drop == 2 ? 1 : 2;
  // T = dp/dw for the unscaled chart w = (p_a, p_b), then each corner's pixels a world unit
  // along the two axes, |D pi T e|.
  Mat2 dw;
  dw << p[1][c.a] - p[0][c.a], p[2][c.a] - p[0][c.a], p[1][c.b] - p[0][c.b], p[2][c.b] - p[0][c.b];
  if (!(std::abs(dw.determinant()) > 0)) return c;
  Eigen::Matrix<double, 3, 2> dp;
  dp << p[1] - p[0], p[2] - p[0];
  const Eigen::Matrix<double, 3, 2> t = dp * dw.inverse();
  Vec2 most(0, 0), least(1e300, 1e300);
  bool in_view = true;
  for (const Vec3& q : p) {
    const Vec3 pc = camera.to_camera(q);
    if (!(-pc.z() > camera.spec().near)) return c;
    // Rows of a face's whole chart: only for faces within the view, grown by a margin (a face
    // running far past it, beside the camera say, is walked, and its squares off screen culled).
    const Vec3 h = camera.k() * pc;
    const double x = h.x() / h.z(), y = h.y() / h.z(), margin = 64;
    in_view &= x > -margin && y > -margin && x < camera.width() + margin && y < camera.height() + margin;
    const Eigen::Matrix<double, 2, 2> a = camera.projection_jacobian_at(pc) * t;
    const Vec2 px(a.col(0).norm(), a.col(1).norm());
    most = most.cwiseMax(px), least = least.cwiseMin(px);
  }
  if (!(least.x() > 0 && least.y() > 0) || !most.allFinite()) return c;
  // The power of two nearest the geometric mean of the corners' pixels a unit: within a
  // factor 2 of each corner's where they vary by at most 2 times (2^0.5 from the rounding).
  c.scale = Vec2(std::exp2(std::clamp(std::round(0.5 * std::log2(most.x() * least.x())), -60.0, 60.0)),
                 std::exp2(std::clamp(std::round(0.5 * std::log2(most.y() * least.y())), -60.0, 60.0)));
  c.scaled = true;
  c.single = most.x() <= 2 * least.x() && most.y() <= 2 * least.y();
  c.in_view = c.single && in_view;
  Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const Vec3& q : p) {
    const Vec2 u = Vec2(q[c.a], q[c.b]).cwiseProduct(c.scale);
    lo = lo.cwiseMin(u), hi = hi.cwiseMax(u);
  }
  c.extent =
      static_cast<int>(std::clamp(std::ceil(std::log2(std::max((hi - lo).maxCoeff(), 1.0))) + 1, 0.0, 30.0));
  return c;
}

// Face f's corners in level-0 texels (its UVs', or its own chart's) and T = dp/du.
// Returns the own chart, or a default one (OwnChart::single false) for a texture's UVs.
OwnChart face_chart(const SceneObject& object, const Camera& camera, size_t f, Vec2 (&u)[3],
                    Eigen::Matrix<double, 3, 2>* tangent) {
  const TriangleMesh& mesh = object.mesh;
  const int tw = object.texture.width(), th = object.texture.height();
  if (!own_chart(object.texture)) {
    for (int c = 0; c < 3; ++c) u[c] = uv_to_texel(mesh.uvs[f][c], tw, th);
    if (tangent) *tangent = tangent_frame(mesh, f, tw, th);
    return {};
  }
  const OwnChart chart = own_chart_of(mesh, camera, f);
  const Vec3 p[3] = {mesh.corner(f, 0), mesh.corner(f, 1), mesh.corner(f, 2)};
  for (int c = 0; c < 3; ++c) u[c] = Vec2(p[c][chart.a], p[c][chart.b]).cwiseProduct(chart.scale);
  if (!tangent) return chart;
  // p(u) = p0 + T (u - u0): T [u1 - u0, u2 - u0] = [p1 - p0, p2 - p0]; zero where degenerate.
  Mat2 du;
  du << u[1] - u[0], u[2] - u[0];
  Eigen::Matrix<double, 3, 2> dp;
  dp << p[1] - p[0], p[2] - p[0];
  *tangent = std::abs(du.determinant()) > 1e-300 ? Eigen::Matrix<double, 3, 2>(dp * du.inverse())
                                                 : Eigen::Matrix<double, 3, 2>::Zero();
  return chart;
}

// Per face, which of its edges (bit e: corners e, e + 1) bound a band of the magnified levels
// (FaceSampler::raw_level): all but an edge shared with a coplanar face that has the same UVs at
// both its corners, across which the texel lattice and the face map run on unchanged (the
// diagonal of a quad). By sorting the edges, as is_closed does.
std::vector<uint8_t> open_edges(const TriangleMesh& mesh) {
  const size_t n = mesh.face_count();
  std::vector<uint8_t> open(n, 7);
  if (!mesh.has_uvs()) return open;
  struct Edge {
    int a, b;  // vertex indices, a < b
    uint32_t face;
    uint8_t e;
  };
  std::vector<Edge> edges;
  edges.reserve(3 * n);
  for (size_t f = 0; f < n; ++f)
    for (uint8_t e = 0; e < 3; ++e) {
      const int a = mesh.faces[f][e], b = mesh.faces[f][(e + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), static_cast<uint32_t>(f), e});
    }
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
    return std::tie(x.a, x.b, x.face) < std::tie(y.a, y.b, y.face);
  });
  auto normal = [&](size_t f) {
    return Vec3((mesh.corner(f, 1) - mesh.corner(f, 0)).cross(mesh.corner(f, 2) - mesh.corner(f, 0)));
  };
  auto uv_at = [&](size_t f, int vertex) {
    for (int c = 0; c < 3; ++c)
      if (mesh.faces[f][c] == vertex) return mesh.uvs[f][c];
    return Vec2(Vec2::Constant(std::nan("")));
  };
  for (size_t i = 0; i + 1 < edges.size(); ++i) {
    const Edge &x = edges[i], &y = edges[i + 1];
    if (x.a != y.a || x.b != y.b || (i + 2 < edges.size() && edges[i + 2].a == x.a && edges[i + 2].b == x.b))
      continue;  // not shared, or by more than two faces
    const Vec3 nx = normal(x.face), ny = normal(y.face);
    const bool coplanar = nx.dot(ny) >= (1 - 1e-9) * nx.norm() * ny.norm();
    const bool same_uvs =
        uv_at(x.face, x.a) == uv_at(y.face, x.a) && uv_at(x.face, x.b) == uv_at(y.face, x.b);
    if (coplanar && same_uvs) open[x.face] &= ~(1 << x.e), open[y.face] &= ~(1 << y.e);
  }
  return open;
}

// The level-0 footprint at world point pw of a face with tangent frame T.
PrincipalFootprint minification(const Camera& camera, const Vec3& pw,
                                const Eigen::Matrix<double, 3, 2>& tangent) {
  return footprint_of(camera.projection_jacobian(pw) * tangent);
}

// The level from which every texel of a texture's levels has one value, its mean: the pyramid's
// top where it is one texel under wrap or mirror (sample_levels), else none (a huge number).
double mean_level(const Texture& texture) {
  const int top = quadtree_levels(texture);
  const TextureLevel& l = texture.level(top);
  return repeats(texture) && l.width == 1 && l.height == 1 ? top : 1e9;
}

// The continuous level at a point of a face whose texture is `uniform` or not. Past the mean's
// level a texture is as good as uniform, and takes the uniform rule, reached by a steep ramp so
// the level has no jump: a wrapped texture minified past one repeat a pixel makes a few samples
// a pixel, not the pyramid's dozens.
double sample_level(const PrincipalFootprint& f, double lod_footprint, bool uniform, double mean) {
  if (uniform) return uniform_level(f, lod_footprint);
  const double level = texel_level(f, lod_footprint);
  if (!(level > mean)) return level;
  return std::max(mean, std::min(uniform_level(f, lod_footprint), mean + 4 * (level - mean)));
}

// The levels face f's walk runs over: from the coarsest with a share anywhere on the face down
// to the finest, from the level at its corners and centroid with half a level to spare (the
// minification of a plane's perspective map grows with depth, so it peaks at a corner; the
// margin covers the rest). A face reaching behind the near plane starts at the top and goes
// as fine as its corners in front ask. {0, 0}: every point of the face is at level 0, sampled
// by rows as without a pyramid.
struct LevelRange {
  int start = 0, finest = 0;
};
LevelRange face_levels(const Camera& camera, const SceneObject& object, size_t f,
                       const SampleOptions& options, int top) {
  if (!options.pyramid) return {};
  const bool uniform = object.texture.is_uniform();
  Vec2 chart[3];
  Eigen::Matrix<double, 3, 2> tangent;
  const OwnChart own = face_chart(object, camera, f, chart, &tangent);
  // A uniform face scaled to the screen at level 0 alone: by rows within the view, else walked
  // down from a square holding the face, its squares off screen culled.
  if (own.in_view) return {};
  if (own.single) return {std::min(own.extent, top), 0};
  const double mean = mean_level(object.texture);
  const Vec3 p0 = object.mesh.corner(f, 0);
  const Vec2 u0 = chart[0];
  const Vec2 corners[4] = {chart[0], chart[1], chart[2], (chart[0] + chart[1] + chart[2]) / 3};
  double most = -1e300, least = 1e300;
  int finest = INT_MAX;
  bool straddles = false;
  for (const Vec2& uc : corners) {
    const Vec3 pw = p0 + tangent * (uc - u0);
    if (!(-camera.to_camera(pw).z() > camera.spec().near)) {
      straddles = true;
      continue;
    }
    const PrincipalFootprint fp = minification(camera, pw, tangent);
    const double level = sample_level(fp, options.lod_footprint, uniform, mean);
    most = std::max(most, level), least = std::min(least, level);
    // Half a level to spare; about level 0, the magnified rule's own margin (finest_texel_level).
    finest = std::min(finest, uniform || level >= 0.5 ? static_cast<int>(std::floor(level - 0.5))
                                                      : finest_texel_level(fp, options.lod_footprint));
  }
  LevelRange r;
  r.start = straddles || !std::isfinite(most)
                ? top
                : static_cast<int>(std::clamp(std::ceil(most + 0.5), double(kFinestLevel), double(top)));
  // Levels below the finest have no share on the face: not enumerated (a face wholly at coarse
  // levels, a constant material over UVs of many repeats, has no finer lattice walked). A face
  // across the near plane is magnified without bound near it: its walk may go to the finest.
  r.finest = straddles || !std::isfinite(least) ? kFinestLevel : std::clamp(finest, kFinestLevel, r.start);
  return r;
}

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
  // level `start` down to `finest` (face_levels), with a lattice for each of those; false if
  // the face covers no texels (a degenerate chart triangle). plane is left -1 (no face map yet).
  bool start_face(size_t f, int levels, int start, int finest_level, uint8_t open_edges = 7) {
    open = open_edges;
    face = f, plane = -1, top = levels, finest = finest_level, start_level = std::max(start, finest_level);
    lattice.clear();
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
    u_min = u[0].cwiseMin(u[1]).cwiseMin(u[2]);
    u_max = u[0].cwiseMax(u[1]).cwiseMax(u[2]);
    for (int l = finest; l <= std::max(start, finest); ++l) {
      const double scale = std::ldexp(1.0, -l);
      lattice.emplace_back(u[0] * scale, u[1] * scale, u[2] * scale);
    }
    return true;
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
  Mat2 du_inv;
  Vec2 edge_normal[3];     ///< inward unit normals of the edges u[e] -> u[e + 1]
  uint8_t open = 7;        ///< the edges that bound the magnified band (open_edges)
  double orientation = 0;  ///< det [u1 - u0, u2 - u0]: which side of each edge is inside
  Eigen::Matrix<double, 3, 2> tangent;
  std::vector<LatticeTriangle> lattice;  ///< per level from `finest` up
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

  // Whether the part in front of the near plane of a square across it may reach the view: its
  // corners in front and its edges' crossings of the near plane, projected (a convex polygon in
  // front of the camera projects to the hull of its corners'), grown by `margin` pixels.
  bool front_part_in_view(const Corner (&c)[4], double margin) const {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    auto add = [&](const Vec3& pc) {
      const Vec3 h = k * pc;
      x0 = std::min(x0, h.x() / h.z()), x1 = std::max(x1, h.x() / h.z());
      y0 = std::min(y0, h.y() / h.z()), y1 = std::max(y1, h.y() / h.z());
    };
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
    return !(x1 < -margin || y1 < -margin || x0 > camera.width() + margin || y0 > camera.height() + margin);
  }

  // Where a texel square lies, from its corners (i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1):
  // wholly behind the near plane, wholly off screen by more than any splat of it could reach,
  // across the near plane, or possibly in view.
  Place place(const Corner (&c)[4]) const {
    int behind = 0;
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const Corner& q : c) {
      if (!q.in_front) {
        ++behind;
        continue;
      }
      x0 = std::min(x0, q.x), x1 = std::max(x1, q.x);
      y0 = std::min(y0, q.y), y1 = std::max(y1, q.y);
    }
    if (behind == 4) return Place::behind;
    if (behind > 0) return Place::straddles_near;
    const double reach = options.kernel_reach * std::max({x1 - x0, y1 - y0, 1.0}) + 2;
    if (x1 < -reach || y1 < -reach || x0 > camera.width() + reach || y0 > camera.height() + reach)
      return Place::off_screen;
    return Place::in_view;
  }

  // The level-0 footprint J = (D pi T)^-1 at texture point uc (in front of the camera).
  PrincipalFootprint minification_at(const Vec2& uc) const {
    return minification(camera, p[0] + tangent * (uc - u[0]), tangent);
  }

  // The level at texture point uc with level-0 footprint f. A magnified texel whose kernel's
  // support (its reconstruction reach R, in texels) lies inside its own face needs no finer
  // level: there the face's map is exact, and the level-0 lattice of kernels is backward's own
  // reconstruction at every pixel (the same sum of the same texels' weights). The magnified levels are for
  // the band within the kernel's reach of a face's edges, where a silhouette, a border or the next face's
  // plane begins (a curved mesh's facets: all of them); from R to 2 R texels inside, the level runs back to
  // 0, so the shares stay continuous.
  double raw_level(const PrincipalFootprint& f, const Vec2& uc) const {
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
    if (t > 0 && lattice[level - finest].covers(i, j)) emit(level, i, j, center, texel, t);
    if (!descend || level == finest) return;
    // Across the near plane the square's level says nothing of its parts: refined down to
    // level 0 always, and past it (the magnified levels, where a line across a face has 4096
    // squares a texel at the finest) only where its part in front may reach the view and its
    // center's level asks for it.
    const bool refine = where == Place::straddles_near
                            ? level > 0 || (front_part_in_view(c, options.kernel_reach + 2) &&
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
    if (!lattice[level - finest].covers(i, j)) return;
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
  // run back to level 0 (raw_level), with a texel to spare.
  bool past_band(const Vec2& center, double texel) const {
    return edge_distance(center) >= 2 * options.reconstruction_reach + texel;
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
    const int walked = std::max(std::min(start, band), finest);
    for (int level = start; level > walked; --level) squares(level, band, job, false);
    squares(walked, band, job, true);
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
    const int i0 = static_cast<int>(std::floor(u_min.x() / size)),
              i1 = static_cast<int>(std::floor(u_max.x() / size));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        if (may_overlap(i, j, size)) {
          const Corner c[4] = {corner(i, j, size), corner(i + 1, j, size), corner(i, j + 1, size),
                               corner(i + 1, j + 1, size)};
          visit(level, i, j, c, descend);
        }
  }

  static int64_t ceil_div(int64_t a, int64_t b) {  // b > 0
    return a >= 0 ? (a + b - 1) / b : -((-a) / b);
  }
};

}  // namespace

bool face_map(const Camera& camera, const Vec3 (&p)[3], const Vec2 (&u)[3], FaceMap& map) {
  Mat3 m, uv;
  for (int c = 0; c < 3; ++c) {
    m.col(c) = camera.k() * camera.to_camera(p[c]);
    uv.col(c) = Vec3(u[c].x(), u[c].y(), 1);
  }
  if (!(std::abs((m / m.cwiseAbs().maxCoeff()).determinant()) > 1e-14)) return false;
  map.to_texture = uv * m.inverse();
  if (!(std::abs((uv / uv.cwiseAbs().maxCoeff()).determinant()) > 1e-14)) return false;
  map.to_screen = map.to_texture.inverse();
  map.has_depth = true;
  map.near = camera.spec().near;
  // The face's image (FaceMap::edge), where it lies in front.
  bool in_front = true;
  Vec2 q[3];
  for (int c = 0; c < 3; ++c) {
    const Vec3& h = m.col(c);
    q[c] = Vec2(h.x() / h.z(), h.y() / h.z());
    in_front &= h.z() >= map.near && q[c].allFinite();
  }
  const double twice_area = (q[1] - q[0]).x() * (q[2] - q[0]).y() - (q[1] - q[0]).y() * (q[2] - q[0]).x();
  if (in_front && twice_area != 0) {
    map.has_image = true;
    map.x0 = std::min({q[0].x(), q[1].x(), q[2].x()}), map.x1 = std::max({q[0].x(), q[1].x(), q[2].x()});
    map.y0 = std::min({q[0].y(), q[1].y(), q[2].y()}), map.y1 = std::max({q[0].y(), q[1].y(), q[2].y()});
    for (int e = 0; e < 3; ++e) {
      const Vec2 a = q[e], b = q[(e + 1) % 3], d = b - a;
      // inside: the side of the third corner, (d x (x - a)) sign(area) >= 0, as a unit normal
      const double sign = twice_area > 0 ? 1 : -1, len = d.norm();
      const double na = -d.y() * sign / len, nb = d.x() * sign / len;
      map.edge[e][0] = na, map.edge[e][1] = nb, map.edge[e][2] = -(na * a.x() + nb * a.y());
    }
  }
  return map.to_texture.allFinite() && map.to_screen.allFinite();
}

int sample_levels(const Texture& texture) {
  const int levels = quadtree_levels(texture);
  if (own_chart(texture)) return kCoarsestLevel;
  const TextureLevel& top = texture.level(levels);
  return repeats(texture) && top.width == 1 && top.height == 1 ? kCoarsestLevel : levels;
}

int quadtree_levels(const Texture& texture) {
  int levels = 0;
  while (levels + 1 < texture.level_count() && texture.width() % (2 << levels) == 0 &&
         texture.height() % (2 << levels) == 0)
    ++levels;
  return levels;
}

SurfaceSamples make_surface_samples(const std::vector<SceneObject>& objects, const Camera& camera,
                                    const SampleOptions& options, int threads) {
  SurfaceSamples r;
  stream_surface_samples(objects, camera, options, threads, r,
                         [&](std::span<const std::span<const Splat>> parts) {
                           for (const auto& part : parts)
                             r.splats.insert(r.splats.end(), part.begin(), part.end());
                         });
  return r;
}

namespace {

// The area of triangle t that lies in the strip ya <= y <= yb: a band's samples are about this.
double strip_area(const Vec2 t[3], double ya, double yb) {
  ConvexPolygon<8> p;
  for (int c = 0; c < 3; ++c) p.push(t[c]);
  p = clip(p, [&](const Vec2& u) { return u.y() - ya; });
  p = clip(p, [&](const Vec2& u) { return yb - u.y(); });
  return area(p);
}

struct SamplingPlan {
  std::vector<int> object_levels;  ///< each object's levels above level 0 (0: level 0 only)
  std::vector<int> band_levels;    ///< each object's level whose rows its large faces are cut in
  std::vector<char> closed;        ///< per object: a closed mesh, whose faces turned away are culled
  std::vector<char> inside_out;    ///< per object: closed, and wound inwards (inward_wound)
  std::vector<char> turned;        ///< per face of every object: culled whole (turned_away)
  std::vector<int8_t> start;       ///< per face of every object: its start level (face_levels)
  std::vector<int8_t> finest;      ///< per face of every object: its finest level (face_levels)
  std::vector<uint8_t> open;       ///< per face of every object: open_edges
  std::vector<size_t> map_base;    ///< per object: its first face's index into the face maps
  size_t face_total = 0;
  std::vector<Job> jobs;
  std::vector<size_t> wave_start;  ///< waves of consecutive jobs: [wave_start[w], wave_start[w + 1])
  std::vector<size_t> expected;    ///< per job: its share of the wave's buffer, in samples
  size_t most = 0;                 ///< the largest wave's samples
};

// Faces turned away (on closed meshes) make no samples: known here, so they take no room in a
// wave (waves sized by all texels would hold a fraction of their samples, and each wave's
// splatting starts and drains its pipeline of batches). And each face's start level.
void survey_faces(const std::vector<SceneObject>& objects, const Camera& camera, const SampleOptions& options,
                  int threads, SamplingPlan& plan) {
  size_t total = 0;
  for (const SceneObject& o : objects) total += o.mesh.face_count();
  plan.turned.assign(total, 0);
  plan.start.assign(total, 0);
  plan.finest.assign(total, 0);
  size_t base = 0;
  for (size_t oi = 0; oi < objects.size(); ++oi) {
    const SceneObject& o = objects[oi];
    const bool closed = is_closed(o.mesh);
    const bool inside_out = closed && inward_wound(o.mesh);
    plan.closed.push_back(closed);
    plan.inside_out.push_back(inside_out);
    const std::vector<uint8_t> open =
        options.pyramid ? open_edges(o.mesh) : std::vector<uint8_t>(o.mesh.face_count(), 7);
    plan.open.insert(plan.open.end(), open.begin(), open.end());
    const int top = plan.object_levels[oi];
    in_arena(threads, [&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, o.mesh.face_count(), 1024), [&](const auto& range) {
        for (size_t f = range.begin(); f != range.end(); ++f) {
          const Vec3 p[3] = {o.mesh.corner(f, 0), o.mesh.corner(f, 1), o.mesh.corner(f, 2)};
          plan.turned[base + f] = closed && turned_away(camera, p, inside_out);
          if (plan.turned[base + f]) continue;
          const LevelRange r = face_levels(camera, o, f, options, top);
          plan.start[base + f] = static_cast<int8_t>(r.start),
                            plan.finest[base + f] = static_cast<int8_t>(r.finest);
        }
      });
    });
    base += o.mesh.face_count();
  }
}

// Jobs in output order: runs of up to 256 small faces and 2^12 texels, or one band of rows of a
// large face (a plane of two triangles is otherwise one job on one thread). A run of 256 of
// bunny-text's faces is 19k texels, more than half a wave, and held up the wave's other thread.
// The pyramid cuts a large face in rows of level 4: its coarser levels' texels are few (a 4096^2
// texture has 22k above level 4), each looked at by one band.
constexpr int kBandLevel = 4;

void plan_jobs(const std::vector<SceneObject>& objects, const Camera& camera, SamplingPlan& plan) {
  constexpr size_t kFacesPerJob = 256;
  constexpr double kTexelsPerJob = 1 << 12;
  std::vector<Job>& jobs = plan.jobs;
  for (size_t o = 0; o < objects.size(); ++o) {
    plan.map_base.push_back(plan.face_total);
    const TriangleMesh& mesh = objects[o].mesh;
    const Texture& texture = objects[o].texture;
    // Bands of rows at the band level, of about 2^14 texels at level 0 (so a wave holds a few).
    const int band_level = std::min(plan.object_levels[o], kBandLevel);
    plan.band_levels.push_back(band_level);
    const int band = std::clamp((16384 / std::max(texture.width(), 1)) >> band_level, 1, 64);
    const double top = std::ldexp(1.0, band_level);
    const size_t n = mesh.face_count();
    size_t run_start = 0;
    double run_texels = 0, run_samples = 0, run_rows = 0;
    bool run_lod = false;
    for (size_t f = 0; f <= n; ++f) {
      int r0 = 0, r1 = 0, face_band = band;
      double texels = 0, lo = 1e300, hi = -1e300;
      Vec2 t[3];
      if (f < n) {
        face_chart(objects[o], camera, f, t, nullptr);
        for (int c = 0; c < 3; ++c) lo = std::min(lo, t[c].y()), hi = std::max(hi, t[c].y());
        // A face whose finest level is coarser than the band level has 2^-(finest - band) of
        // its rows there: its bands are as many times taller, so each holds about as many samples.
        face_band = band << std::clamp(plan.finest[plan.face_total + f] - band_level, 0, 20);
        texels =
            0.5 * std::abs((t[1] - t[0]).x() * (t[2] - t[0]).y() - (t[1] - t[0]).y() * (t[2] - t[0]).x());
        // The band rows holding the level-0 rows the face's cells may take (level0_cells).
        r0 = static_cast<int>(std::floor((std::max(-1e9, std::floor(lo)) - 1) / top));
        r1 = static_cast<int>(std::floor(std::min(1e9, std::ceil(hi)) / top)) + 1;
      }
      const bool large = f < n && hi - lo > 2.0 * face_band * top;  // over two bands' rows
      const bool sampled = f < n && !plan.turned[plan.face_total + f];
      // Only a face at level 0 throughout has samples known ahead: its texels.
      const bool lod = sampled &&
                       (plan.start[plan.face_total + f] != 0 || plan.finest[plan.face_total + f] != 0),
                 level0 = sampled && !lod;
      if (f == n || large || f - run_start == kFacesPerJob || run_texels + texels > kTexelsPerJob) {
        if (f > run_start)
          jobs.push_back({o, run_start, f, INT_MIN, INT_MAX, true, true, run_samples, run_rows, run_lod});
        run_start = f, run_texels = 0, run_samples = 0, run_rows = 0, run_lod = false;
      }
      if (large) {
        for (int r = r0; r < r1; r += face_band) {
          const int rb = std::min(r1, r + face_band);
          jobs.push_back({o, f, f + 1, r, rb, r == r0, rb == r1,
                          level0 ? strip_area(t, r * top, rb * top) : 0, level0 ? (rb - r) * top : 0, lod});
        }
        run_start = f + 1;
      } else {
        run_texels += texels;
        if (level0) run_samples += texels, run_rows += (r1 - r0) * top;
        run_lod |= lod;
      }
    }
    plan.face_total += n;
  }
}

constexpr size_t kWaveJobs = 64;

// Waves of consecutive jobs, at most kWaveSamples samples each unless one job alone has more
// (coarser levels' samples reckoned as below), so the samples in flight
// take a bounded memory; and each job's share of the wave's one buffer, sized up front to its
// samples, with a texel more per row for the edges (a vector per job, kept from wave to wave,
// would hold more than the wave in flight).
void plan_waves(SamplingPlan& plan) {
  constexpr double kWaveSamples = 1 << 15;
  const std::vector<Job>& jobs = plan.jobs;
  plan.wave_start = {0};
  double samples = 0;
  for (size_t ji = 0; ji < jobs.size(); ++ji) {
    // The samples of a job's faces on coarser levels are not known ahead, and their level-0
    // texels overstate them many times (ground-horizon: 16.8M texels, 0.86M samples): each such
    // job counts as a quarter of a wave: with two waves in flight, each holds its samples
    // (docs/benchmarks.md has the measurement).
    const double job_samples = jobs[ji].samples + (jobs[ji].lod ? kWaveSamples / 4 : 0);
    if (ji > plan.wave_start.back() &&
        (samples + job_samples > kWaveSamples || ji - plan.wave_start.back() == kWaveJobs))
      plan.wave_start.push_back(ji), samples = 0;
    samples += job_samples;
  }
  plan.wave_start.push_back(jobs.size());
  plan.expected.assign(jobs.size(), 0);
  for (size_t wave = 0; wave + 1 < plan.wave_start.size(); ++wave) {
    size_t total = 0;
    for (size_t ji = plan.wave_start[wave]; ji < plan.wave_start[wave + 1]; ++ji) {
      if (jobs[ji].samples > 0)
        plan.expected[ji] = static_cast<size_t>(jobs[ji].samples * 1.02 + jobs[ji].rows) + 64;
      total += plan.expected[ji];
    }
    plan.most = std::max(plan.most, total);
  }
}

// The samples of one job, into `out`, counted into `counts`; the first band of each face stores
// its map into `maps`. `made` counts every job's samples against the budget.
void sample_job(const Job& job, const SceneObject& object, const Camera& camera, const SampleOptions& options,
                const SamplingPlan& plan, JobSamples& out, SampleCounts& counts, std::vector<FaceMap>& maps,
                std::atomic<uint64_t>& made) {
  const int levels = plan.object_levels[job.object];
  counts.by_level.assign(levels + 1, 0);
  counts.below_level0.assign(-kFinestLevel, 0);
  // One sampler for the job's faces, set anew for each: so its per-level lattice keeps its
  // buffer (a fresh vector for every face was a malloc per face).
  FaceSampler s(camera, object, options, out, counts, plan.closed[job.object] != 0,
                plan.inside_out[job.object] != 0);
  for (size_t f = job.first_face; f < job.end_face; ++f) {
    const size_t before = counts.made;
    const size_t map_index = plan.map_base[job.object] + f;
    if (!s.start_face(f, levels, plan.start[map_index], plan.finest[map_index], plan.open[map_index]))
      continue;
    FaceMap map;
    if (face_map(camera, s.p, s.u, map)) {
      s.plane = static_cast<int32_t>(map_index);
      if (job.first_band) maps[map_index] = map;
    }
    if (!plan.turned[map_index])
      s.run(plan.start[map_index], plan.band_levels[job.object], job);
    else if (levels == 0)
      s.count_turned_away(job.row0, job.row1);
    else if (job.first_band)  // the pyramid's quadtree is not walked: a face is counted once
      ++counts.skipped_back_facing;
    if ((made += counts.made - before) > options.budget)
      input_error(options.where,
                  "forward mapping would make more than {}M surface samples, the budget: lower the texture "
                  "size, the uv scale or the filter's max_footprint",
                  options.budget / 1'000'000);
  }
}

}  // namespace

bool serial_stages() {
  static const bool serial = [] {
    const char* v = std::getenv("SPLAT_STAGES");
    return v && std::string_view(v) == "serial";
  }();
  return serial;
}

void stream_surface_samples(const std::vector<SceneObject>& objects, const Camera& camera,
                            const SampleOptions& options, int threads, SurfaceSamples& r,
                            const SampleSink& sink) {
  SamplingPlan plan;
  for (const SceneObject& o : objects)
    plan.object_levels.push_back(options.pyramid && !o.is_points ? sample_levels(o.texture) : 0);
  survey_faces(objects, camera, options, threads, plan);
  plan_jobs(objects, camera, plan);
  plan_waves(plan);
  r.maps.assign(plan.face_total, FaceMap{});
  r.counts.assign(objects.size(), SampleCounts{});
  // Two waves in flight: while the sink takes wave w (the splatter, tile-parallel), wave w + 1 is
  // sampled into the other buffers, so neither stage's last, unbalanced tasks leave a thread idle.
  // The sink gets the waves in order, one at a time; a wave's maps are written before it is
  // sampled further (each face's by its first band), so the sink reads no map being written.
  struct Wave {
    SplatList buffer;                   // allocated once: a fresh buffer's first touch is slow here
    std::vector<JobSamples> sinks;      // the jobs' shares of the buffer
    std::vector<SplatList> job_splats;  // past a job's share, and the pyramid's
    std::vector<std::span<const Splat>> parts;
  };
  Wave waves[2];
  for (Wave& w : waves) w.buffer.resize(plan.most), w.sinks.resize(kWaveJobs), w.job_splats.resize(kWaveJobs);
  std::vector<size_t> share_start(kWaveJobs + 1);
  std::vector<SampleCounts> job_counts(kWaveJobs);
  std::atomic<uint64_t> made{0};
  const size_t wave_count = plan.wave_start.size() - 1;
  // The waves hold about as many samples each, so the waves splatted measure the render's work.
  Progress progress("render", wave_count, options.quiet);
  in_arena(threads, [&] {
    tbb::task_group sinking;  // the sink of the wave before the one being sampled
    for (size_t wave = 0; wave < wave_count; ++wave) {
      Wave& wv = waves[wave % 2];
      const size_t first = plan.wave_start[wave], end = plan.wave_start[wave + 1];
      for (size_t ji = first; ji < end; ++ji)
        share_start[ji - first + 1] = share_start[ji - first] + plan.expected[ji];
      tbb::parallel_for(first, end, [&](size_t ji) {
        const size_t slot = ji - first;
        // The job's counts are held here, on its own task, while it runs: held in the slots'
        // arrays, neighbouring jobs on two threads would write the same cache lines at every
        // sample (the counters, the vectors' ends): false sharing.
        SampleCounts counts;
        // The job's share of the wave's buffer holds its level-0 faces' samples; those of
        // faces on coarser levels, not known ahead, grow in the job's own vector.
        SplatList& overflow = wv.job_splats[slot];
        overflow.clear();
        if (!plan.jobs[ji].lod) SplatList().swap(overflow);
        JobSamples& out = wv.sinks[slot];
        out = {wv.buffer.data() + share_start[slot], share_start[slot + 1] - share_start[slot], 0, &overflow};
        sample_job(plan.jobs[ji], objects[plan.jobs[ji].object], camera, options, plan, out, counts, r.maps,
                   made);
        job_counts[slot] = std::move(counts);
      });
      sinking.wait();  // wave - 1 is splatted: its buffers are free, and the sink is in order
      wv.parts.clear();
      for (size_t ji = first; ji < end; ++ji) {
        // The job's samples in the order made: its share, then what passed it.
        const JobSamples& out = wv.sinks[ji - first];
        if (out.size > 0) wv.parts.emplace_back(out.share, out.size);
        if (!wv.job_splats[ji - first].empty())
          wv.parts.emplace_back(wv.job_splats[ji - first].data(), wv.job_splats[ji - first].size());
        r.counts[plan.jobs[ji].object].merge(job_counts[ji - first]);
      }
      // A slot this wave left idle lets its buffer go: kept, the idle slots held more samples
      // than the wave in flight.
      for (size_t q = end - first; q < wv.job_splats.size(); ++q) SplatList().swap(wv.job_splats[q]);
      if (serial_stages()) {
        sink(wv.parts);
        progress.tick();
      } else {
        sinking.run([&sink, &wv, &progress] {
          sink(wv.parts);
          progress.tick();
        });
      }
    }
    sinking.wait();
  });
}

}  // namespace splat
