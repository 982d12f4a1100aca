#include "mesh/shape/shapes.hpp"

#include <cmath>
#include <functional>

namespace splat {

namespace {

struct SurfacePoint {
  Vec3 position, normal;
};

// A (nu x nv)-cell grid over (u, v) in [0, 1]^2 with its own vertices per row and column, so the
// closing seam has u = 0 on one side and u = 1 on the other. Each triangle is wound so that its
// geometric normal agrees with the analytic one; degenerate ones (at poles) are dropped later.
TriangleMesh grid(int nu, int nv, const std::function<SurfacePoint(double, double)>& f) {
  TriangleMesh m;
  std::vector<Vec3> normals;
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) {
      const SurfacePoint p = f(static_cast<double>(i) / nu, static_cast<double>(j) / nv);
      m.positions.push_back(p.position);
      normals.push_back(p.normal);
    }
  auto id = [&](int i, int j) { return j * (nu + 1) + i; };
  auto uv = [&](int v) {
    return Vec2(static_cast<double>(v % (nu + 1)) / nu, static_cast<double>(v / (nu + 1)) / nv);
  };
  auto add = [&](int a, int b, int c) {
    const Vec3 g = (m.positions[b] - m.positions[a]).cross(m.positions[c] - m.positions[a]);
    if (g.dot(normals[a] + normals[b] + normals[c]) < 0) std::swap(b, c);
    m.faces.push_back({a, b, c});
    m.uvs.push_back({uv(a), uv(b), uv(c)});
    m.normals.push_back({normals[a], normals[b], normals[c]});
  };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      add(id(i, j), id(i + 1, j), id(i, j + 1));
      add(id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
    }
  validate(m);
  return m;
}

std::pair<int, int> segments(const Params& p) {
  const std::vector<double> s = p.numbers("segments", 2);
  for (double d : s)
    if (d < 1 || d > 4096 || d != std::floor(d))
      usage_error(p.where(), "segments must be whole numbers in [1, 4096]");
  return {static_cast<int>(s[0]), static_cast<int>(s[1])};
}

ParamInfo segments_param(int a, int b) {
  return {"segments", Json::array({a, b}), "tessellation [u, v]"};
}

double positive(const Params& p, const std::string& key) {
  return p.number_in(key, 1e-9, 1e9);
}

std::vector<RegistryEntry<TriangleMesh>> entries() {
  std::vector<RegistryEntry<TriangleMesh>> e;
  e.push_back({"plane",
               "the x-z plane, normal +y, u along +x, v along +z",
               {{"size", Json::array({2, 2}), "extent [x, z]"}, segments_param(1, 1)},
               [](const Params& p) {
                 const std::vector<double> size = p.numbers("size", 2);
                 if (size[0] <= 0 || size[1] <= 0) usage_error(p.where(), "plane size must be positive");
                 auto [nu, nv] = segments(p);
                 return std::make_unique<TriangleMesh>(grid(nu, nv, [=](double u, double v) {
                   return SurfacePoint{Vec3((u - 0.5) * size[0], 0, (v - 0.5) * size[1]), Vec3(0, 1, 0)};
                 }));
               }});
  e.push_back({"sphere",
               "a UV sphere around +y",
               {{"radius", 1.0, "radius"}, segments_param(64, 32)},
               [](const Params& p) {
                 const double r = positive(p, "radius");
                 auto [nu, nv] = segments(p);
                 return std::make_unique<TriangleMesh>(grid(nu, nv, [=](double u, double v) {
                   const double phi = 2 * M_PI * u, theta = M_PI * (1 - v);  // theta from +y
                   const Vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta),
                                -std::sin(theta) * std::sin(phi));
                   return SurfacePoint{r * n, n};
                 }));
               }});
  e.push_back(
      {"torus",
       "a torus around +y",
       {{"major", 1.0, "radius of the ring"}, {"minor", 0.35, "radius of the tube"}, segments_param(96, 32)},
       [](const Params& p) {
         const double big = positive(p, "major"), small = positive(p, "minor");
         auto [nu, nv] = segments(p);
         return std::make_unique<TriangleMesh>(grid(nu, nv, [=](double u, double v) {
           const double phi = 2 * M_PI * u, psi = 2 * M_PI * v;
           const Vec3 ring(std::cos(phi), 0, -std::sin(phi));
           const Vec3 n = std::cos(psi) * ring + std::sin(psi) * Vec3(0, 1, 0);
           return SurfacePoint{big * ring + small * n, n};
         }));
       }});
  e.push_back({"cylinder",
               "an open cylinder along y",
               {{"radius", 1.0, "radius"}, {"height", 2.0, "height"}, segments_param(64, 1)},
               [](const Params& p) {
                 const double r = positive(p, "radius"), h = positive(p, "height");
                 auto [nu, nv] = segments(p);
                 return std::make_unique<TriangleMesh>(grid(nu, nv, [=](double u, double v) {
                   const double phi = 2 * M_PI * u;
                   const Vec3 n(std::cos(phi), 0, -std::sin(phi));
                   return SurfacePoint{r * n + Vec3(0, (v - 0.5) * h, 0), n};
                 }));
               }});
  e.push_back(
      {"cube",
       "a cube, each face its own [0, 1] UV square",
       {{"size", 2.0, "edge length"}, segments_param(1, 1)},
       [](const Params& p) {
         const double s = positive(p, "size") / 2;
         auto [nu, nv] = segments(p);
         auto cube = std::make_unique<TriangleMesh>();
         // Each face: normal n, in-plane axes a (u) and b (v).
         const Vec3 axes[6][3] = {{{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
                                  {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
                                  {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}}};
         for (const auto& ax : axes) {
           TriangleMesh face = grid(nu, nv, [&](double u, double v) {
             return SurfacePoint{s * (ax[0] + (2 * u - 1) * ax[1] + (2 * v - 1) * ax[2]), ax[0]};
           });
           const int base = static_cast<int>(cube->positions.size());
           cube->positions.insert(cube->positions.end(), face.positions.begin(), face.positions.end());
           for (auto f : face.faces) cube->faces.push_back({f[0] + base, f[1] + base, f[2] + base});
           cube->uvs.insert(cube->uvs.end(), face.uvs.begin(), face.uvs.end());
           cube->normals.insert(cube->normals.end(), face.normals.begin(), face.normals.end());
         }
         return cube;
       }});
  return e;
}

}  // namespace

const Registry<TriangleMesh>& shape_registry() {
  static const Registry<TriangleMesh> registry("shape", entries());
  return registry;
}

}  // namespace splat
