/// The rasterizer and the mesh ScreenMap: coverage, exact Jacobians, equivalence with the warp.

#include <doctest/doctest.h>

#include <random>

#include <fmt/format.h>

#include "core/texture/procedural.hpp"
#include "helpers.hpp"
#include "mesh/raster/raster.hpp"
#include "mesh/shape/shapes.hpp"
#include "splat/backward/mesh_map.hpp"
#include "splat/render/render_scene.hpp"
#include "splat/scene/scene.hpp"
#include "splat/scene/scene_objects.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

TEST_CASE("triangles sharing edges cover every pixel of their union exactly once") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> coord(-5.0, 69.0);
  for (int trial = 0; trial < 200; ++trial) {
    // A fan of 5 triangles around a center point: a star-shaped union with shared spokes.
    const Vec2 center(32 + coord(rng) / 10, 32 + coord(rng) / 10);
    std::vector<Vec2> rim;
    for (int k = 0; k < 5; ++k) {
      const double a = 2 * M_PI * (k + std::uniform_real_distribution<double>(0.1, 0.9)(rng)) / 5;
      const double r = std::uniform_real_distribution<double>(10, 40)(rng);
      rim.push_back(center + r * Vec2(std::cos(a), std::sin(a)));
    }
    // Sometimes on exact pixel centers, where the fill rule decides.
    if (trial % 3 == 0)
      for (Vec2& p : rim) p = (p.array() - 0.5).round() + 0.5;
    std::vector<int> count(64 * 64, 0);
    for (int k = 0; k < 5; ++k)
      for_each_covered_pixel(center, rim[k], rim[(k + 1) % 5], 64, 64,
                             [&](int x, int y) { ++count[y * 64 + x]; });
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) {
        REQUIRE(count[y * 64 + x] <= 1);
        // Pixel centers strictly inside a fan triangle (away from every edge) are covered.
        const Vec2 p(x + 0.5, y + 0.5);
        for (int k = 0; k < 5; ++k) {
          const Vec2 a = center, b = rim[k], c = rim[(k + 1) % 5];
          auto e = [](const Vec2& u, const Vec2& v, const Vec2& q) {
            return ((v - u).x() * (q - u).y() - (v - u).y() * (q - u).x()) / (v - u).norm();
          };
          const double s = e(a, b, c) > 0 ? 1 : -1;
          if (s * e(a, b, p) > 0.01 && s * e(b, c, p) > 0.01 && s * e(c, a, p) > 0.01)
            REQUIRE(count[y * 64 + x] == 1);
        }
      }
  }
}

TEST_CASE("count_covered_pixels_in counts the cells for_each_covered_pixel_in visits, in any window") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coord(-20.0, 40.0);
  uint64_t total = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Vec2 p[3];
    for (Vec2& q : p) q = Vec2(coord(rng), coord(rng));
    if (trial % 3 == 0)  // corners on cell centers, where the fill rule decides
      for (Vec2& q : p) q = (q.array() - 0.5).round() + 0.5;
    // A window that may cut the triangle, lie past it or be empty.
    const int x0 = static_cast<int>(coord(rng)), y0 = static_cast<int>(coord(rng));
    const int x1 = x0 + trial % 40, y1 = y0 + (trial * 7) % 40;
    uint64_t visited = 0;
    for_each_covered_pixel_in(p[0], p[1], p[2], x0, y0, x1, y1, [&](int x, int y) {
      CHECK((x >= x0 && x < x1 && y >= y0 && y < y1));
      ++visited;
    });
    REQUIRE(count_covered_pixels_in(p[0], p[1], p[2], x0, y0, x1, y1) == visited);
    total += visited;
  }
  CHECK(total > 5000);  // the windows hold some of their triangles (7,572 cells with this seed)
}

namespace {

Scene scene_from(const std::string& json) {
  return parse_scene(nlohmann::json::parse(json), "test.json");
}

const char* kSphereScene = R"({
  "camera": {"eye": [0.3, 0.5, 3.0], "target": [0, 0, 0], "fov_y_deg": 40, "width": 160, "height": 160},
  "shading": {"model": "none"},
  "objects": [{"mesh": {"shape": "sphere", "segments": [24, 12]},
               "texture": {"procedural": "checker", "size": [256, 128]}}]
})";

}  // namespace

TEST_CASE("per-pixel J equals central differences of u across neighbouring pixels on the same face") {
  const Scene scene = scene_from(kSphereScene);
  const Camera camera(scene.camera, "test");
  std::vector<SceneObject> objects = build_objects(scene);
  RasterStats stats;
  const GBuffer g = rasterize(camera, {&objects[0].mesh}, stats);
  const auto maps = face_homographies(g, {&objects[0].mesh}, {{256, 128}});
  const MeshScreenMap map(g, maps, 0);
  std::vector<TexelQuery> row(160), up(160), down(160);
  int checked = 0;
  double worst_relative = 0;
  for (int y = 1; y < 159; ++y) {
    map.map_span(y, 0, 160, row.data());
    map.map_span(y - 1, 0, 160, up.data());
    map.map_span(y + 1, 0, 160, down.data());
    for (int x = 1; x < 159; ++x) {
      const int32_t f = g.face_at(x, y);
      if (f < 0 || g.face_at(x - 1, y) != f || g.face_at(x + 1, y) != f || g.face_at(x, y - 1) != f ||
          g.face_at(x, y + 1) != f)
        continue;
      Mat2 fd;
      fd.col(0) = (row[x + 1].u - row[x - 1].u) / 2;
      fd.col(1) = (down[x].u - up[x].u) / 2;
      worst_relative = std::max(worst_relative, (fd - row[x].jacobian).norm() / row[x].jacobian.norm());
      REQUIRE((fd - row[x].jacobian).norm() <= 0.01 * row[x].jacobian.norm());
      ++checked;
    }
  }
  MESSAGE(fmt::format("J vs central differences: worst relative difference {:.2e} over {} pixels",
                      worst_relative, checked));
  CHECK(checked > 1000);
  CHECK(stats.pixels > 5000);
}

TEST_CASE("a plane rendered backward equals splat warp of its texture by the equivalent homography") {
  const Scene scene = scene_from(R"({
    "camera": {"eye": [0.2, 1.1, 2.2], "target": [0, 0, -0.3], "fov_y_deg": 45, "width": 200, "height": 150},
    "shading": {"model": "none"},
    "objects": [{"mesh": {"shape": "plane", "size": [3, 2]},
                 "texture": {"procedural": "zoneplate", "size": [300, 200]}, "address": "clamp"}]
  })");
  // The analytic map: texel (s, t) -> plane point -> screen, inverted. With s = u W, t = (1 - v) H
  // and the plane's x = (u - 1/2) 3, z = (v - 1/2) 2: P = A (s, t, 1).
  const Camera camera(scene.camera, "test");
  const double w = 300, h = 200;
  const Vec3 a0(3 / w, 0, 0), a1(0, 0, -2 / h), a2(-1.5, 0, 1.0);
  Mat3 forward;
  forward.col(0) = camera.k() * (camera.to_camera(a0 + scene.camera.eye));  // R a0
  forward.col(1) = camera.k() * (camera.to_camera(a1 + scene.camera.eye));
  forward.col(2) = camera.k() * camera.to_camera(a2);  // R (a2 - eye)
  const Homography screen_to_texel(forward.inverse());
  const Image texture = make_procedural("zoneplate:size=[300,200]", "test");
  for (const std::string spec : {"jsinc", "ewa", "trilinear"}) {
    CAPTURE(spec);
    SceneRenderOptions ro;
    ro.filter_spec = spec;
    ro.quiet = true;
    const SceneRender r = render_scene(scene, Mapping::backward, ro);
    const Image warped = test::warp(texture, screen_to_texel, spec, 200, 150, Address::clamp);
    double worst = 0;
    int covered = 0;
    for (int y = 0; y < 150; ++y)
      for (int x = 0; x < 200; ++x) {
        if (r.color.at(x, y).a == 0) continue;
        ++covered;
        for (int c = 0; c < 3; ++c)
          worst = std::max(worst, std::abs(double(r.color.at(x, y)[c]) - warped.at(x, y)[c]));
      }
    MESSAGE(
        fmt::format("{}: plane render vs warp by the analytic homography: max difference {:.2e} over {} px",
                    spec, worst, covered));
    CHECK(covered > 10000);
    CHECK(worst <= 1e-4);
    // The filter looked up the covered pixels only; the rest are counted as background.
    const auto& fs = r.stats["filter_stats"];
    CHECK(fs["lookups"].get<int>() == 200 * 150);
    CHECK(fs["background"].get<int>() == 200 * 150 - covered);
    CHECK(fs["invalid"].get<int>() == 0);
  }
}

TEST_CASE(
    "camera intrinsics: a principal point moved by whole pixels moves the image, fx and fy scale it apart") {
  // Backward mapping is per pixel through the depth pass's exact maps: moving cx by 8 px moves
  // every pixel's values by 8 px, bit for bit (the vertices' screen positions move by a whole
  // number, the fixed-point edge tests alike).
  const std::string base = std::string(SPLAT_SOURCE_DIR) + "/scenes/torus-checker.json";
  const std::vector<std::string> small = {"camera.width=96", "camera.height=72"};
  SceneRenderOptions o;
  o.quiet = true;
  const SceneRender a = render_scene(load_scene(base, small), Mapping::backward, o);
  std::vector<std::string> moved = small;
  moved.push_back("camera.cx=56");
  moved.push_back("camera.cy=30");
  const SceneRender b = render_scene(load_scene(base, moved), Mapping::backward, o);
  size_t differ = 0, covered = 0;
  for (int y = 0; y < 66; ++y)
    for (int x = 0; x < 88; ++x) {
      covered += std::isfinite(a.depth[static_cast<size_t>(y + 6) * 96 + x]);
      for (int c = 0; c < 4; ++c) differ += a.color.at(x, y + 6)[c] != b.color.at(x + 8, y)[c];
    }
  CHECK(covered > 1000);
  CHECK(differ == 0);
  // fx twice fy: the torus twice as wide as tall as with fx = fy, about its centre's column.
  std::vector<std::string> wide = small, square = small;
  wide.push_back("camera.fx=60"), wide.push_back("camera.fy=30");
  square.push_back("camera.fx=30"), square.push_back("camera.fy=30");
  auto extent = [&](const SceneRender& r) {
    int x0 = 96, x1 = -1, y0 = 72, y1 = -1;
    for (int y = 0; y < 72; ++y)
      for (int x = 0; x < 96; ++x)
        if (std::isfinite(r.depth[static_cast<size_t>(y) * 96 + x]))
          x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    return std::pair{x1 - x0 + 1, y1 - y0 + 1};
  };
  const auto [sw, sh] = extent(render_scene(load_scene(base, square), Mapping::backward, o));
  const auto [ww, wh] = extent(render_scene(load_scene(base, wide), Mapping::backward, o));
  CHECK(wh == sh);
  CHECK(ww == doctest::Approx(2 * sw).epsilon(0.05));
}

TEST_CASE("a constant texture renders as that constant on every covered pixel, for every filter") {
  Scene scene = scene_from(R"({
    "camera": {"eye": [0, 2.0, 2.6], "target": [0, 0, 0], "fov_y_deg": 40, "width": 96, "height": 96},
    "shading": {"model": "none"},
    "objects": [{"mesh": {"shape": "torus", "segments": [48, 16]},
                 "texture": {"procedural": "constant", "color": [0.2, 0.5, 0.7], "size": [64, 32]}}]
  })");
  for (const auto& entry : filter_registry().entries()) {
    CAPTURE(entry.name);
    SceneRenderOptions ro;
    ro.filter_spec = entry.name == "supersample" ? "supersample:n=2" : entry.name;
    ro.quiet = true;
    const SceneRender r = render_scene(scene, Mapping::backward, ro);
    int covered = 0;
    for (size_t i = 0; i < r.color.pixel_count(); ++i) {
      const Rgba& c = r.color.data()[i];
      if (c.a == 0) continue;
      ++covered;
      REQUIRE(c.r == doctest::Approx(0.2).epsilon(1e-4));
      REQUIRE(c.g == doctest::Approx(0.5).epsilon(1e-4));
      REQUIRE(c.b == doctest::Approx(0.7).epsilon(1e-4));
    }
    CHECK(covered > 2000);
  }
}

TEST_CASE("a ground triangle running behind the camera covers exactly the pixels whose rays meet it") {
  // The triangle lies in the plane y = -1 and reaches behind the eye, so the rasterizer cuts it
  // at the near plane: at near = 2.5 the cut runs across the view (the ground's bottom rows lie
  // nearer, at depth 1.7); at near = 1e-6 the cut's corners lie some 10^7 pixels off screen and
  // the guard band cuts it again. Expected: a pixel is covered where the ray through its center
  // meets the triangle at depth >= near (pixels within 0.01 of an edge or 1% of the near
  // plane are not judged).
  TriangleMesh ground;
  ground.positions = {Vec3(-50, -1, 5), Vec3(50, -1, 5), Vec3(0, -1, -100),  // the ground
                      Vec3(0, 0, 5),    Vec3(1, 0, 5),   Vec3(0, 1, 5),      // wholly behind
                      Vec3(0, 0, -2),   Vec3(0, 1, -3),  Vec3(0, 0, -4)};    // edge-on: x = 0
  ground.faces = {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}};
  for (double near : {2.5, 1e-6}) {
    CAPTURE(near);
    CameraSpec spec;
    spec.eye = Vec3(0, 0, 0), spec.target = Vec3(0, 0, -1), spec.fov_y_deg = 60;
    spec.width = spec.height = 64, spec.near = near;
    const Camera camera(spec, "test");
    RasterStats stats;
    const GBuffer g = rasterize(camera, {&ground}, stats, 2);
    CHECK(stats.faces == 3);
    CHECK(stats.behind == 1);
    CHECK(stats.edge_on == 1);
    const Mat3 k_inv = camera.k().inverse();
    Vec3 a = camera.to_camera(ground.corner(0, 0)), b = camera.to_camera(ground.corner(0, 1)),
         c = camera.to_camera(ground.corner(0, 2));
    const Vec3 n = (b - a).cross(c - a);
    int judged = 0, covered = 0, wrong = 0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) {
        // The camera-space point at depth 1 on the pixel's ray (homogeneous = K p, depth = d).
        const Vec3 r = k_inv * Vec3(x + 0.5, y + 0.5, 1);
        const double t = n.dot(a) / n.dot(r);  // the ray t r meets the plane; depth t
        const Vec3 q = t * r;
        auto side = [&](const Vec3& u, const Vec3& v) { return n.dot((v - u).cross(q - u)) / n.norm(); };
        const double e = std::min({side(a, b), side(b, c), side(c, a)});
        if (t > 0 && (std::abs(e) < 0.01 || std::abs(t - near) < 1e-2 * near)) continue;
        const bool expected = t > 0 && e > 0 && t >= near;
        const bool seen = g.face_at(x, y) >= 0;
        ++judged, covered += seen, wrong += seen != expected;
      }
    INFO(fmt::format("{} pixels judged, {} covered, {} wrong", judged, covered, wrong));
    CHECK(judged > 4000);
    CHECK(covered > (near > 1 ? 900 : 1900));  // the lower half of the view, less the near rows
    CHECK(wrong == 0);
  }
}

TEST_SUITE_END();
