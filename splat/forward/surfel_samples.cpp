#include "splat/forward/surfel_samples.hpp"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

#include "core/base/parallel.hpp"
#include "core/geometry/footprint.hpp"
#include "mesh/lod/surfel_tree.hpp"
#include "splat/forward/level_of_detail.hpp"

namespace splat {

namespace {

// The surfel's plane in units of its radius, centred on it, to the screen: the point (u, v) of
// the plane, c + h (u e1 + v e2), lands at to_screen (u, v, 1) in homogeneous pixels whose third
// coordinate is its depth. It is face_map's (Eq. 1) for the plane's points c, c + h e1, c + h e2
// and the texels (0, 0), (1, 0), (0, 1), in closed form: [m1 - m0, m2 - m0, m0] with m the
// points' K-projections.
Mat3 surfel_to_screen(const Camera& camera, const Mat3& k, const Vec3& pc, const Vec3& c, const Vec3& e1,
                      const Vec3& e2, double h) {
  const Vec3 m0 = k * pc, m1 = k * camera.to_camera(c + h * e1), m2 = k * camera.to_camera(c + h * e2);
  Mat3 m;
  m << m1 - m0, m2 - m0, m0;
  return m;
}

// The derivative d(x, y)/d(u, v) (pixels per unit) of the plane's map to the screen at (u, v):
// with (x w, y w, w) = m (u, v, 1), (m's top rows - (x, y) its last row) / w; (x, y) and w there.
Mat2 screen_jacobian(const Mat3& m, double u, double v, double& x, double& y, double& w) {
  const Vec3 q = m * Vec3(u, v, 1);
  w = q.z(), x = q.x() / w, y = q.y() / w;
  Mat2 a;
  a << (m(0, 0) - x * m(2, 0)) / w, (m(0, 1) - x * m(2, 1)) / w, (m(1, 0) - y * m(2, 0)) / w,
      (m(1, 1) - y * m(2, 1)) / w;
  return a;
}

bool front_facing(const Camera& camera, const Vec3& c, const Vec3& n) {
  return n.dot(camera.spec().eye - c) > 0;
}

// Whether the splat of a surfel lies off screen by more than any kernel could reach: the texels'
// test (surface_samples.cpp, FaceSampler::place) on the square of one radius about its center,
// the surfel's texel; never where part of it is behind the near plane.
bool off_screen(const Camera& camera, const Mat3& to_screen, double kernel_reach) {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const double a : {-0.5, 0.5})
    for (const double b : {-0.5, 0.5}) {
      const Vec3 q = to_screen * Vec3(a, b, 1);
      if (!(q.z() >= camera.spec().near)) return false;
      x0 = std::min(x0, q.x() / q.z()), x1 = std::max(x1, q.x() / q.z());
      y0 = std::min(y0, q.y() / q.z()), y1 = std::max(y1, q.y() / q.z());
    }
  const double reach = kernel_reach * std::max({x1 - x0, y1 - y0, 1.0}) + 2;
  return x1 < -reach || y1 < -reach || x0 > camera.width() + reach || y0 > camera.height() + reach;
}

// A magnified surfel's disc, in units of its spacing: a square lattice's points all lie within
// 1/sqrt(2) of one of its surfels, so discs of 0.75 leave no gaps on it and overlap by 0.77 of a
// cell (their colors blend there); an irregular cloud's spacing follows its local density.
constexpr double kCellRadius = 0.75;

// One object's walk: its cloud, its tree, and what the level of detail needs.
struct SurfelWalk {
  const Camera& camera;
  const SampleOptions& options;
  const PointCloud& cloud;
  const SurfelTree& tree;
  Mat3 k;
  int top;  // the tree's top level in use (0: the cloud alone)

  // Where one part of the walk puts its splats, their face maps (indexed from 0 within the
  // part) and its counts.
  struct Visit {
    int level;
    uint32_t i;  // in the tree's order (level 0: an index into leaf_order)
    double rho;
  };
  struct Out {
    SplatList splats;
    std::vector<FaceMap> maps;
    SampleCounts counts;
    std::vector<Visit> stack, children;  // walk()'s, kept so that a walk allocates nothing

    // Empty, its storage kept, counting levels 0 .. levels - 1.
    void reset(int levels) {
      splats.clear(), maps.clear();
      counts = SampleCounts{};
      counts.by_level.assign(levels, 0);
      counts.below_level0.assign(-kFinestLevel, 0);
    }
  };

  // Node i of `level` (0: the cloud) splatted with `rho` of its weight; returns the part of
  // `rho` its children are to carry. The level of detail is the texels' (level_of_detail.hpp)
  // with a node's radius as the texel, seen face-on: a node stands for a curved patch whose
  // children face many ways, so its own tilt says nothing of theirs (judged by its tilt, a
  // grazing node at a silhouette took a coarse level whose splat reached far past it). lambda =
  // lod_level of a footprint of depth / (f r) radii per pixel on both axes is how many levels
  // coarser than the node it wants. The node takes share 1 + lambda of what reaches it for
  // -1 < lambda < 0 (the texels' 1 - |lambda' - L|, lambda' = L + lambda), all of it for
  // lambda >= 0 and none for lambda <= -1; its children, about half as wide, have lambda about
  // one more and take nearly all of the rest. The shares along each path from a root to a leaf
  // sum to 1, so each leaf's area is splatted once.
  double visit(int level, uint32_t i, double rho, Out& out) const {
    const PointCloud& c = level == 0 ? cloud : tree.levels[level - 1];
    SampleCounts& n = out.counts;
    const Vec3& p = c.position[i];
    const Vec3 pc = camera.to_camera(p);
    // The node's radius judges its level (as it bounds its disc); its lattice unit is below.
    const double h = c.radius[i];
    const bool ahead = -pc.z() >= camera.spec().near;
    double share = 1;
    if (level > 0) {
      // Behind the near plane, only the leaves are culled: a node there may have children
      // ahead of it.
      PrincipalFootprint face_on;
      face_on.s1 = face_on.s2 = -pc.z() / (camera.focal() * h);
      share = ahead ? std::clamp(1 + lod_level(face_on, options.lod_footprint), 0.0, 1.0) : 0;
      if (!(share > 0)) return rho;
    }
    const double rest = rho * (1 - share);
    ++n.made;
    if (!ahead) {
      ++n.behind;
      return rest;
    }
    if (!front_facing(camera, p, c.normal[i])) {
      ++n.back_facing;
      return rest;
    }
    const auto [e1, e2] = surfel_frame(c.normal[i]);
    // The kernel's unit on the surfel's plane: for the interpolating kernels its spacing, the
    // square root of its area per point (a square lattice's spacing), not its radius, which is
    // some 2 spacings (the 12th neighbour's distance, so the discs overlap and hide what lies
    // behind): sized by the radius, jsinc's 3 units reached 6 spacings past the cloud's last
    // surfels, a halo around its silhouette. The smoothing kernels (ewa, gaussian) keep the
    // radius: their Gaussian of half a unit needs the overlap to cover an irregular cloud.
    const double unit = options.surfel_spacing ? std::sqrt(c.area[i]) : h;
    FaceMap map;
    map.to_screen = surfel_to_screen(camera, k, pc, p, e1, e2, unit);
    if (off_screen(camera, map.to_screen, options.kernel_reach)) {
      ++n.skipped_off_screen;
      return rest;
    }
    // A = D pi T (pixels per unit), the homography's derivative at the center.
    double cx, cy, w;
    const Mat2 a = screen_jacobian(map.to_screen, 0, 0, cx, cy, w);
    // The plane seen edge-on or degenerate: no map, as face_map finds.
    const bool plane = std::abs((map.to_screen / map.to_screen.cwiseAbs().maxCoeff()).determinant()) > 1e-14;
    if (plane) map.to_texture = map.to_screen.inverse();
    map.has_depth = true, map.near = camera.spec().near;
    if (!(std::abs(a.determinant()) > 1e-12) || !a.allFinite() || !plane || !map.to_texture.allFinite() ||
        !map.to_screen.allFinite()) {
      ++n.degenerate;
      return rest;
    }
    ++n.by_level[level];
    bool clamped = false;
    // The filter's budget, at every level (not the texels' kLodBudget: a node's level is chosen
    // face-on, so it needs no more, and a grazing splat's support, s1 radii along its major
    // axis, would reach its plane's horizon).
    const Mat2 jac = clamp_footprint(a.inverse(), options.max_footprint, &clamped);
    n.footprint_caps += clamped;
    Splat s{};
    s.x = static_cast<float>(cx), s.y = static_cast<float>(cy);
    s.j11 = static_cast<float>(jac(0, 0)), s.j12 = static_cast<float>(jac(0, 1));
    s.j21 = static_cast<float>(jac(1, 0)), s.j22 = static_cast<float>(jac(1, 1));
    const Vec3f& color = c.color[i];
    s.color = {color.x(), color.y(), color.z(), 1};
    const Vec3& nrm = c.normal[i];
    s.nx = static_cast<float>(nrm.x()), s.ny = static_cast<float>(nrm.y()),
    s.nz = static_cast<float>(nrm.z());
    s.face = static_cast<int32_t>(out.maps.size());
    out.maps.push_back(map);
    // The kernel integrates to 1 over the disc's r^2 units of area; the surfel stands for its
    // area per point, so its weight is scaled to that: a cloud's weights then sum to about 1.
    const double weight = rho * share * c.area[i] / (unit * unit);
    // Magnified (its face-on footprint, depth / (f unit) units a pixel, at texel_level below 0):
    // the surfel's disc is sampled finer, as a magnified texel is (magnified()).
    PrincipalFootprint face_on;
    face_on.s1 = face_on.s2 = -pc.z() / (camera.focal() * unit);
    // One level coarser than a texel's: cells of 2/3 to 8/3 px; a surfel's color is constant
    // over its disc, so finer cells would add samples and nothing else.
    const double lambda =
        options.pyramid ? std::min(0.0, texel_level(face_on, options.lod_footprint) + 1) : 0;
    const double level0 = std::clamp(1 + lambda, 0.0, 1.0);  // level 0's share, 1 - |lambda - 0|
    if (level0 > 0) {
      s.u = 0, s.v = 0, s.texel = 1, s.share = static_cast<float>(weight * level0);
      out.splats.push_back(s);
    }
    if (lambda < 0) {
      const int finer = std::max(kFinestLevel, static_cast<int>(std::floor(lambda)));
      for (const int l : {finer, finer + 1})
        if (l < 0)
          magnified(l, std::max(0.0, 1 - std::abs(std::max(lambda, double(kFinestLevel)) - l)), weight, s,
                    map.to_screen, out);
    }
    return rest;
  }

  // A magnified surfel's samples at level l < 0: the points of the lattice of cells 2^l units
  // within kCellRadius of its center, each with the surfel's color, its share t of the level's
  // part and an even part of the surfel's weight. Their kernels are about a cell, so a magnified
  // surfel's leakage past the cloud's silhouette is its disc and a few cells, not its kernel's 3
  // units, each many pixels. `s` is the surfel's own splat (its
  // normal, color, face map), `m` its plane's map to the screen in units.
  void magnified(int l, double t, double weight, Splat s, const Mat3& m, Out& out) const {
    if (!(t > 0)) return;
    const double cell = std::ldexp(1.0, l), r = kCellRadius;
    const int n = static_cast<int>(std::ceil(r / cell));
    const size_t first = out.splats.size();
    for (int j = -n; j < n; ++j)
      for (int i = -n; i < n; ++i) {
        const double u = (i + 0.5) * cell, v = (j + 0.5) * cell;
        if (u * u + v * v > r * r) continue;
        double x, y, w;
        Mat2 a = screen_jacobian(m, u, v, x, y, w);
        if (!(w > 0)) continue;
        a *= cell;
        if (!(std::abs(a.determinant()) > 1e-12)) continue;
        const Mat2 jac = a.inverse();
        s.x = static_cast<float>(x), s.y = static_cast<float>(y);
        s.j11 = static_cast<float>(jac(0, 0)), s.j12 = static_cast<float>(jac(0, 1));
        s.j21 = static_cast<float>(jac(1, 0)), s.j22 = static_cast<float>(jac(1, 1));
        s.u = static_cast<float>(i + 0.5), s.v = static_cast<float>(j + 0.5),
        s.texel = static_cast<float>(cell);
        out.splats.push_back(s);
      }
    const size_t count = out.splats.size() - first;
    // The lattice's kernels sum to 1 at each point of the disc: its count of cells' area.
    const float each = static_cast<float>(weight * t / (std::max<size_t>(count, 1) * cell * cell));
    for (size_t k = first; k < out.splats.size(); ++k) out.splats[k].share = each;
    out.counts.made += count;
    out.counts.below_level0[-1 - l] += count;
  }

  // Visits v and queues its children with what it leaves them, in their stored order.
  void step(const Visit& v, Out& out, std::vector<Visit>& children) const {
    const double rest = visit(v.level, v.level == 0 && top > 0 ? tree.leaf_order[v.i] : v.i, v.rho, out);
    if (v.level == 0 || !(rest > 0)) return;
    const auto [first, last] = tree.children[v.level - 1][v.i];
    for (uint32_t c = first; c < last; ++c) children.push_back({v.level - 1, c, rest});
  }

  // v's subtree, depth first, children in their stored order: a fixed order of splats.
  void walk(const Visit& v, Out& out) const {
    out.stack.assign(1, v);
    while (!out.stack.empty()) {
      const Visit w = out.stack.back();
      out.stack.pop_back();
      out.children.clear();
      step(w, out, out.children);
      out.stack.insert(out.stack.end(), out.children.rbegin(), out.children.rend());
    }
  }
};

}  // namespace

void stream_surfels(const std::vector<SceneObject>& objects, const Camera& camera,
                    const SampleOptions& options, int threads, std::vector<FaceMap>& maps,
                    std::vector<SampleCounts>& counts, const SampleSink& sink) {
  // The tree's top levels are walked on one thread, level by level, down to a level of at least
  // kFrontier nodes (or the leaves); that level's subtrees then in waves of about kWave leaves,
  // each wave walked in kParts parts in parallel into their own lists and handed on in order:
  // the same splats, in the same order, for any thread count. A part takes runs of nodes of
  // about kRun leaves, the wave's runs dealt to the parts in turn: the splatter cuts the wave
  // into batches of consecutive splats and splats a batch's tiles in parallel, so a batch should
  // meet tiles enough for both threads but not every tile of the wave: one part's compact patch
  // of small splats falls on a few tiles, and nodes dealt one by one spread each batch over
  // every tile, which each batch then loads (docs/points.md has the measurements).
  constexpr size_t kFrontier = 4096, kWave = 1 << 17, kParts = 128, kRun = 256;
  // The sink splats a wave before it returns, so a wave's maps are dropped after it: the maps in
  // hand are one wave's, however large the cloud.
  SplatList wave;
  auto hand_on = [&](std::span<SurfelWalk::Out> parts, SampleCounts& count) {
    const size_t base = maps.size();
    std::vector<size_t> offset(parts.size() + 1, base);
    for (size_t q = 0; q < parts.size(); ++q) offset[q + 1] = offset[q] + parts[q].maps.size();
    maps.resize(offset.back());
    in_arena(threads, [&] {
      tbb::parallel_for(size_t(0), parts.size(), [&](size_t q) {
        for (Splat& s : parts[q].splats) s.face += static_cast<int32_t>(offset[q]);
        std::copy(parts[q].maps.begin(), parts[q].maps.end(), maps.begin() + static_cast<long>(offset[q]));
      });
    });
    // One list for the splatter: one span, not a part's each, so that its batches are whole.
    wave.clear();
    for (SurfelWalk::Out& out : parts) {
      count.merge(out.counts);
      wave.insert(wave.end(), out.splats.begin(), out.splats.end());
    }
    const std::span<const Splat> all(wave.data(), wave.size());
    sink(std::span<const std::span<const Splat>>(&all, 1));
    maps.resize(base);
  };
  for (size_t o = 0; o < objects.size(); ++o) {
    if (!objects[o].is_points) continue;
    const SurfelTree& tree = objects[o].tree;
    const int top = options.pyramid ? tree.level_count() - 1 : 0;
    const SurfelWalk walk{camera, options, objects[o].cloud, tree, camera.k(), top};
    counts[o].by_level.assign(tree.level_count(), 0);
    std::vector<SurfelWalk::Visit> frontier;
    const size_t roots = top == 0 ? objects[o].cloud.size() : tree.levels[top - 1].size();
    for (size_t r = 0; r < roots; ++r) frontier.push_back({top, static_cast<uint32_t>(r), 1});
    SurfelWalk::Out upper;
    upper.reset(tree.level_count());
    while (frontier.size() < kFrontier && !frontier.empty() && frontier[0].level > 0) {
      std::vector<SurfelWalk::Visit> next;
      for (const SurfelWalk::Visit& v : frontier) walk.step(v, upper, next);
      frontier = std::move(next);
    }
    hand_on(std::span<SurfelWalk::Out>(&upper, 1), counts[o]);
    // A node of level l has about 4^l leaves below it.
    const int level = frontier.empty() ? 0 : frontier[0].level;
    const size_t per_wave = std::max<size_t>(kParts, kWave >> std::min(2 * level, 16));
    const size_t run = std::max<size_t>(1, kRun >> std::min(2 * level, 8));
    // The parts' lists are kept from wave to wave: their storage is allocated (and its pages
    // faulted in) once.
    std::vector<SurfelWalk::Out> parts(kParts);
    for (size_t first = 0; first < frontier.size(); first += per_wave) {
      const size_t last = std::min(frontier.size(), first + per_wave);
      in_arena(threads, [&] {
        tbb::parallel_for(size_t(0), kParts, [&](size_t q) {
          SurfelWalk::Out& out = parts[q];
          out.reset(tree.level_count());
          for (size_t r = first + q * run; r < last; r += kParts * run)
            for (size_t v = r; v < std::min(last, r + run); ++v) walk.walk(frontier[v], out);
        });
      });
      hand_on(parts, counts[o]);
    }
  }
}

}  // namespace splat
