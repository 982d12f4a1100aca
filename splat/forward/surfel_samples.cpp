#include "splat/forward/surfel_samples.hpp"

#include <algorithm>
#include <cmath>

#include "core/footprint.hpp"
#include "mesh/surfel_tree.hpp"

namespace splat {

namespace {

// The surfel's plane map in units of its radius, centred on it; false if the plane is seen
// edge-on or degenerate.
bool surfel_map(const Camera& camera, const Vec3& c, const Vec3& e1, const Vec3& e2, double h, FaceMap& map) {
  const Vec3 p[3] = {c, c + h * e1, c + h * e2};
  const Vec2 u[3] = {Vec2(0, 0), Vec2(1, 0), Vec2(0, 1)};
  return face_map(camera, p, u, map);
}

bool front_facing(const Camera& camera, const Vec3& c, const Vec3& n) {
  return n.dot(camera.spec().eye - c) > 0;
}

}  // namespace

void stream_surfels(const std::vector<SceneObject>& objects, const Camera& camera,
                    const SampleOptions& options, std::vector<FaceMap>& maps,
                    std::vector<SampleCounts>& counts, const SampleSink& sink) {
  constexpr size_t kWave = 1 << 15;
  SplatList wave;
  wave.reserve(kWave);
  auto flush = [&] {
    if (wave.empty()) return;
    const std::span<const Splat> part(wave.data(), wave.size());
    sink(std::span<const std::span<const Splat>>(&part, 1));
    wave.clear();
  };
  const Mat3 k = camera.k();
  for (size_t o = 0; o < objects.size(); ++o) {
    if (!objects[o].is_points) continue;
    const PointCloud& cloud = objects[o].cloud;
    const SurfelTree& tree = objects[o].tree;
    SampleCounts& n = counts[o];
    n.by_level.assign(tree.level_count(), 0);
    // Node i of `level` (0: the cloud), its splat if it makes one; `descend` is set, with no
    // splat, when the level of detail wants its children instead: its footprint is less
    // minified than lod_footprint (radii per pixel) and it has children.
    auto visit = [&](int level, uint32_t i, bool& descend) {
      const PointCloud& c = level == 0 ? cloud : tree.levels[level - 1];
      descend = false;
      const Vec3& p = c.position[i];
      const Vec3 pc = camera.to_camera(p);
      const double h = c.radius[i];
      const auto [e1, e2] = surfel_frame(c.normal[i]);
      Eigen::Matrix<double, 3, 2> t;
      t << h * e1, h * e2;
      if (level > 0) {
        // An inner node: its own splat only where its radius spans under 1 / lod_footprint of a
        // pixel, judged at its center, nearer the camera than its plane's horizon or not.
        const double depth = -pc.z();
        const double pixels = depth > 0 ? camera.focal() * h / depth : 1e300;
        if (!(pixels * options.lod_footprint <= 1)) {
          descend = true;
          return;
        }
      }
      ++n.made;
      if (-pc.z() < camera.spec().near) {
        ++n.behind;
        return;
      }
      if (!front_facing(camera, p, c.normal[i])) {
        ++n.back_facing;
        return;
      }
      const Mat2 a = camera.projection_jacobian_at(pc) * t;  // pixels per radius
      FaceMap map;
      if (!(std::abs(a.determinant()) > 1e-12) || !a.allFinite() || !surfel_map(camera, p, e1, e2, h, map)) {
        ++n.degenerate;
        return;
      }
      ++n.by_level[level];
      bool clamped = false;
      const Mat2 jac = clamp_footprint(a.inverse(), options.max_footprint, &clamped);
      n.footprint_caps += clamped;
      const Vec3 x = k * pc;
      Splat s{};
      s.x = static_cast<float>(x.x() / x.z()), s.y = static_cast<float>(x.y() / x.z());
      s.j11 = static_cast<float>(jac(0, 0)), s.j12 = static_cast<float>(jac(0, 1));
      s.j21 = static_cast<float>(jac(1, 0)), s.j22 = static_cast<float>(jac(1, 1));
      const Vec3f& color = c.color[i];
      s.color = {color.x(), color.y(), color.z(), 1};
      const Vec3& nrm = c.normal[i];
      s.nx = static_cast<float>(nrm.x()), s.ny = static_cast<float>(nrm.y()),
      s.nz = static_cast<float>(nrm.z());
      s.face = static_cast<int32_t>(maps.size());
      maps.push_back(map);
      // The kernel integrates to 1 over the disc's r^2 units of area; the surfel stands for its
      // area per point, so its weight is scaled to that: a cloud's weights then sum to about 1.
      s.u = 0, s.v = 0, s.texel = 1, s.share = static_cast<float>(c.area[i] / (h * h));
      wave.push_back(s);
      if (wave.size() == kWave) flush();
    };
    const int top = options.pyramid ? tree.level_count() - 1 : 0;
    if (top == 0) {
      bool descend = false;
      for (size_t i = 0; i < cloud.size(); ++i) visit(0, static_cast<uint32_t>(i), descend);
      continue;
    }
    // Depth first from each root, children in their stored order: a fixed order of splats.
    std::vector<std::pair<int, uint32_t>> stack;
    for (uint32_t r = static_cast<uint32_t>(tree.levels[top - 1].size()); r-- > 0;)
      stack.emplace_back(top, r);
    while (!stack.empty()) {
      const auto [level, i] = stack.back();
      stack.pop_back();
      bool descend = false;
      visit(level, level == 0 ? tree.leaf_order[i] : i, descend);
      if (!descend) continue;
      const auto [first, last] = tree.children[level - 1][i];
      for (uint32_t c = last; c-- > first;) stack.emplace_back(level - 1, c);
    }
  }
  flush();
}

}  // namespace splat
