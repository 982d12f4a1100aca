#include "mesh/shape/uv.hpp"

#include <algorithm>
#include <cmath>

namespace splat {

namespace {

struct Box {
  Vec3 lo, hi;
};

Box bounds(const TriangleMesh& m) {
  Box b{Vec3::Constant(1e300), Vec3::Constant(-1e300)};
  for (const Vec3& p : m.positions) b.lo = b.lo.cwiseMin(p), b.hi = b.hi.cwiseMax(p);
  return b;
}

// Angle around +y in [0, 1), increasing counter-clockwise seen from +y (x towards -z).
double azimuth(const Vec3& d) {
  const double a = std::atan2(-d.z(), d.x()) / (2 * M_PI);
  return a < 0 ? a + 1 : a;
}

void fix_seam(std::array<Vec2, 3>& uv, const std::array<bool, 3>& on_axis) {
  // A corner on the axis (a pole) has no angle of its own: it takes the mean u of the others,
  // before the span test (so it cannot fake a span) and again after the shift (to follow them).
  auto place_poles = [&] {
    for (int k = 0; k < 3; ++k) {
      if (!on_axis[k]) continue;
      double sum = 0;
      int n = 0;
      for (int o = 0; o < 3; ++o)
        if (!on_axis[o]) sum += uv[o].x(), ++n;
      if (n) uv[k].x() = sum / n;
    }
  };
  place_poles();
  const double lo = std::min({uv[0].x(), uv[1].x(), uv[2].x()}),
               hi = std::max({uv[0].x(), uv[1].x(), uv[2].x()});
  if (hi - lo > 0.5)
    for (auto& t : uv)
      if (t.x() < 0.5) t.x() += 1;
  place_poles();
}

}  // namespace

void generate_uvs(TriangleMesh& mesh, const UvSpec& spec) {
  if (spec.source != UvSource::file) {
    const Box box = bounds(mesh);
    const Vec3 center = 0.5 * (box.lo + box.hi), extent = (box.hi - box.lo).cwiseMax(Vec3::Constant(1e-300));
    mesh.uvs.assign(mesh.faces.size(), {});
    for (size_t f = 0; f < mesh.faces.size(); ++f) {
      std::array<bool, 3> on_axis{};
      for (int k = 0; k < 3; ++k) {
        const Vec3 p = mesh.corner(f, k), d = p - center;
        Vec2& uv = mesh.uvs[f][k];
        switch (spec.source) {
          case UvSource::planar: {
            const int a = spec.axis == 0 ? 2 : 0,
                      b = spec.axis == 1 ? 2 : 1;  // x: (z, y), y: (x, z), z: (x, y)
            uv = Vec2((p[a] - box.lo[a]) / extent[a], (p[b] - box.lo[b]) / extent[b]);
            break;
          }
          case UvSource::spherical:
            uv = Vec2(azimuth(d),
                      0.5 + std::asin(std::clamp(d.y() / std::max(d.norm(), 1e-300), -1.0, 1.0)) / M_PI);
            on_axis[k] = std::hypot(d.x(), d.z()) < 1e-12 * std::max(1.0, d.norm());
            break;
          case UvSource::cylindrical:
            uv = Vec2(azimuth(d), (p.y() - box.lo.y()) / extent.y());
            on_axis[k] = std::hypot(d.x(), d.z()) < 1e-12 * std::max(1.0, extent.norm());
            break;
          case UvSource::file:
            break;
        }
      }
      if (spec.source != UvSource::planar) fix_seam(mesh.uvs[f], on_axis);
    }
  }
  for (auto& corners : mesh.uvs)
    for (Vec2& uv : corners) uv = uv.cwiseProduct(spec.scale) + spec.offset;
}

}  // namespace splat
