/// Polygons in mesh files: each face of any size keeps its per-corner UVs (OpenMesh's TriMesh
/// reader kept one fan triangle's only), triangulated by fan (convex) or ear clipping (concave);
/// a quad renders as its two triangles do, in both mappings.

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "helpers.hpp"
#include "mesh/io/load.hpp"
#include "mesh/shape/triangulate.hpp"
#include "splat/render/render_scene.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

namespace {

double triangles_area(const std::vector<Vec3>& p, const std::vector<std::array<int, 3>>& t,
                      double* smallest) {
  double sum = 0;
  *smallest = 1e300;
  for (const auto& tri : t) {
    // Signed, in the x-y plane: every triangle must keep the polygon's winding.
    const Vec3 a = p[tri[1]] - p[tri[0]], b = p[tri[2]] - p[tri[0]];
    const double area = 0.5 * (a.x() * b.y() - a.y() * b.x());
    sum += area;
    *smallest = std::min(*smallest, area);
  }
  return sum;
}

std::string write_text(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

// Points of the x-z plane (seen from above) with UVs u = (x + 1) / 2, v = 1/2 - z, so the 2 x 1
// rectangle 1 2 3 4 covers the texture once; then the given OBJ face lines.
std::string plane_obj(const std::string& faces) {
  return "v -1 0 -0.5\nv 1 0 -0.5\nv 1 0 0.5\nv -1 0 0.5\nv 0 0 -0.5\nv 0 0 0\nv -1 0 0\nv 0 0 -0.8\n"
         "vt 0 1\nvt 1 1\nvt 1 0\nvt 0 0\nvt 0.5 1\nvt 0.5 0.5\nvt 0 0.5\nvt 0.5 1.3\n" +
         faces;
}

SceneRender render_obj(const std::string& obj, Mapping mapping) {
  const std::string scene = fmt::format(R"({{
    "camera": {{"eye": [0, 2.2, 0.9], "target": [0, 0, 0], "fov_y_deg": 45, "width": 96, "height": 72}},
    "shading": {{"model": "none"}},
    "render": {{"filter": "jsinc"}},
    "objects": [{{"mesh": {{"file": "{}"}}, "texture": {{"procedural": "checker", "checks": 6, "size": [64, 64]}},
                 "address": "clamp"}}]}})",
                                        obj);
  SceneRenderOptions o;
  o.quiet = true;
  return render_scene(parse_scene_text(scene, obj + ".json"), mapping, o);
}

}  // namespace

TEST_CASE(
    "triangulate_polygon: a convex polygon of any size is fanned, a concave one of too many corners "
    "refused") {
  // A circle of 2^17 corners, more than ear clipping takes: fanned, of the circle's area.
  const int n = 1 << 17;
  std::vector<Vec3> circle;
  for (int i = 0; i < n; ++i) circle.emplace_back(std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n), 0);
  PolygonFault fault = PolygonFault::crosses_itself;
  double smallest = 0;
  const auto fan = triangulate_polygon(circle, &fault);
  CHECK(fault == PolygonFault::none);
  REQUIRE(fan.size() == static_cast<size_t>(n - 2));
  CHECK(triangles_area(circle, fan, &smallest) ==
        doctest::Approx(n / 2.0 * std::sin(2 * M_PI / n)).epsilon(1e-9));
  // A comb of teeth one past the bound: refused by name; one at the bound is cut, of its area.
  auto comb = [](int teeth) {
    std::vector<Vec3> c;
    for (int i = 0; i < teeth; ++i)
      for (const Vec3& d : {Vec3(0, 1, 0), Vec3(0, 3, 0), Vec3(1, 3, 0), Vec3(1, 1, 0)})
        c.push_back(Vec3(2 * i, 0, 0) + d);
    c.emplace_back(2 * teeth - 1, 0, 0), c.emplace_back(0, 0, 0);
    std::reverse(c.begin(), c.end());  // counter-clockwise, as triangles_area's signs take it
    return c;
  };
  const std::vector<Vec3> over = comb(kMaxConcaveCorners / 4);  // 2 corners past
  CHECK(triangulate_polygon(over, &fault).empty());
  CHECK(fault == PolygonFault::too_many_corners);
  CHECK(polygon_fault_text(fault, over.size()) ==
        "a concave polygon of 16386 corners: more than splat triangulates (16384)");
  const std::vector<Vec3> small = comb(16);  // a base 31 x 1 and 16 teeth 1 x 2
  const auto ears = triangulate_polygon(small, &fault);
  CHECK(fault == PolygonFault::none);
  CHECK(ears.size() == small.size() - 2);
  CHECK(triangles_area(small, ears, &smallest) == doctest::Approx(31 + 16 * 2).epsilon(1e-12));
  CHECK(smallest > 0);
}

TEST_CASE("triangulate_polygon: convex fans, concave ear clipping keeps the area and the winding") {
  double smallest = 0;
  // A convex hexagon: the fan from corner 0.
  std::vector<Vec3> hexagon;
  for (int i = 0; i < 6; ++i) hexagon.emplace_back(std::cos(i * M_PI / 3), std::sin(i * M_PI / 3), 0);
  const auto fan = triangulate_polygon(hexagon);
  REQUIRE(fan.size() == 4);
  CHECK(fan[0] == std::array<int, 3>{0, 1, 2});
  CHECK(fan[3] == std::array<int, 3>{0, 4, 5});
  CHECK(triangles_area(hexagon, fan, &smallest) == doctest::Approx(1.5 * std::sqrt(3.0)).epsilon(1e-12));
  // An L of area 3, its reflex corner at (1, 1): a fan from (0, 0) would cover (1.5, 1.5).
  const std::vector<Vec3> l = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  const auto ears = triangulate_polygon(l);
  REQUIRE(ears.size() == 4);
  CHECK(triangles_area(l, ears, &smallest) == doctest::Approx(3.0).epsilon(1e-12));
  CHECK(smallest > 0);  // every triangle inside, wound as the L
  // Rotated into 3D and wound the other way round: the same triangles' areas.
  std::vector<Vec3> l3;
  for (auto it = l.rbegin(); it != l.rend(); ++it) l3.emplace_back(it->x(), 0.3 * it->y(), it->y());
  CHECK(triangulate_polygon(l3).size() == 4);
  // A bowtie crosses itself: refused.
  PolygonFault fault = PolygonFault::none;
  CHECK(triangulate_polygon(std::vector<Vec3>{{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}}, &fault).empty());
  CHECK(fault == PolygonFault::crosses_itself);
  // A pentagram turns left at every corner, yet crosses itself: refused too.
  std::vector<Vec3> star;
  for (int i = 0; i < 5; ++i) star.emplace_back(std::cos(i * 4 * M_PI / 5), std::sin(i * 4 * M_PI / 5), 0);
  fault = PolygonFault::none;
  CHECK(triangulate_polygon(star, &fault).empty());
  CHECK(fault == PolygonFault::crosses_itself);
  CHECK(polygon_fault_text(fault, 5) ==
        "a polygon of 5 corners that crosses itself: it cannot be triangulated");
  // A square with a corner written twice (a zero-length edge, as Assimp's box_longline.obj has
  // hundreds of): still convex, fanned, of area 1.
  const std::vector<Vec3> twice = {{0, 1, 0}, {0, 0.5, 0}, {0, 0.5, 0}, {0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
  const auto twice_fan = triangulate_polygon(twice, &fault);
  CHECK(fault == PolygonFault::none);
  REQUIRE(twice_fan.size() == 4);
  CHECK(twice_fan[0] == std::array<int, 3>{0, 1, 2});
  CHECK(triangles_area(twice, twice_fan, &smallest) == doctest::Approx(1.0).epsilon(1e-12));
  // Collinear corners have no area: fanned into degenerate triangles, which validation drops.
  CHECK(triangulate_polygon(std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}}).size() == 2);
  // A keyhole: a 4 x 4 square bridged to its 2 x 2 hole, (0, 0) and (1, 1) visited twice. A
  // corner on one of an ear's own is not inside it, so the bridge's ears are cut: 8 triangles,
  // all inside, of the ring's area 12.
  const std::vector<Vec3> keyhole = {{0, 0, 0}, {4, 0, 0}, {4, 4, 0}, {0, 4, 0}, {0, 0, 0},
                                     {1, 1, 0}, {1, 3, 0}, {3, 3, 0}, {3, 1, 0}, {1, 1, 0}};
  const auto ring = triangulate_polygon(keyhole);
  CHECK(ring.size() == 8);
  CHECK(triangles_area(keyhole, ring, &smallest) == doctest::Approx(12.0).epsilon(1e-12));
  CHECK(smallest > 0);
}

TEST_CASE(
    "an OBJ f line of more corners than splat reads is refused by its line, a concave one past the bound "
    "too") {
  const std::string d = test::temp_folder("obj-long-face");
  // A circle of 2^16 + 1 corners on one f line: OpenMesh's reader is quadratic in them.
  const int n = (1 << 16) + 1;
  std::string obj;
  for (int i = 0; i < n; ++i)
    obj += fmt::format("v {} {} 0\n", std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n));
  std::string face = "f";
  for (int i = 1; i <= n; ++i) face += " " + std::to_string(i);
  std::ofstream(d + "/circle.obj") << obj << face << "\n";
  const std::string circle_error =
      fmt::format("circle.obj:{}: 'f' with 65537 corners: more than splat reads (65536)", n + 1);
  CHECK_THROWS_WITH_AS(load_mesh(d + "/circle.obj"), doctest::Contains(circle_error.c_str()), InputError);
  // A comb of 16,386 corners is read, and refused at its triangulation, naming its line.
  std::string comb;
  const int teeth = kMaxConcaveCorners / 4;
  for (int i = 0; i < teeth; ++i)
    comb += fmt::format("v {0} 1 0\nv {0} 3 0\nv {1} 3 0\nv {1} 1 0\n", 2 * i, 2 * i + 1);
  comb += fmt::format("v {} 0 0\nv 0 0 0\nf", 2 * teeth - 1);
  for (int i = 4 * teeth + 2; i >= 1; --i) comb += " " + std::to_string(i);
  std::ofstream(d + "/comb.obj") << comb << "\n";
  const std::string comb_error = fmt::format(
      "comb.obj:{}: a concave polygon of 16386 corners: more than splat triangulates (16384)", 4 * teeth + 3);
  CHECK_THROWS_WITH_AS(load_mesh(d + "/comb.obj"), doctest::Contains(comb_error.c_str()), InputError);
}

TEST_CASE("an OBJ face wound against its neighbour keeps its own vertices and UVs") {
  // The two triangles of a quad share the edge 1-3 in the same direction (a complex edge).
  // OpenMesh adds the second on copies of its vertices, where its UVs landed on other corners
  // (the checker sheared across it); the faces are taken from the f lines as written.
  const std::string d = test::temp_folder("obj-complex-edge");
  std::ofstream(d + "/q.obj") << "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n"
                                 "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3\nf 1/1 4/4 3/3\n";
  const TriangleMesh m = load_mesh(d + "/q.obj");
  CHECK(m.positions.size() == 4);
  REQUIRE(m.face_count() == 2);
  REQUIRE(m.has_uvs());
  for (size_t f = 0; f < 2; ++f)
    for (int k = 0; k < 3; ++k) {
      const Vec3 p = m.corner(f, k);
      CHECK(m.uvs[f][k].x() == doctest::Approx((p.x() + 1) / 2));
      CHECK(m.uvs[f][k].y() == doctest::Approx((p.y() + 1) / 2));
    }
  CHECK(m.corner(1, 1) == Vec3(-1, 1, 0));  // the second face as written: 1, 4, 3
}

TEST_CASE("an OBJ quad keeps every corner's UV, and a concave face loads as its ears") {
  const std::string d = test::temp_folder("polygons");
  const TriangleMesh quad = load_mesh(write_text(d + "/quad.obj", plane_obj("f 1/1 2/2 3/3 4/4\n")));
  REQUIRE(quad.face_count() == 2);
  REQUIRE(quad.has_uvs());
  for (size_t f = 0; f < 2; ++f)
    for (int k = 0; k < 3; ++k) {
      const Vec3 p = quad.corner(f, k);
      CAPTURE(f);
      CAPTURE(k);
      CHECK(quad.uvs[f][k].x() == doctest::Approx((p.x() + 1) / 2));
      CHECK(quad.uvs[f][k].y() == doctest::Approx(0.5 - p.z()));
    }
  // The L 5 2 3 4 7 6 (the rectangle less its quarter x < 0, z < 0): four ears, area 1.5.
  const TriangleMesh l = load_mesh(write_text(d + "/l.obj", plane_obj("f 5/5 2/2 3/3 4/4 7/7 6/6\n")));
  REQUIRE(l.face_count() == 4);
  double area = 0;
  for (size_t f = 0; f < 4; ++f) {
    const Vec3 a = l.corner(f, 1) - l.corner(f, 0), b = l.corner(f, 2) - l.corner(f, 0);
    area += 0.5 * a.cross(b).norm();
    for (int k = 0; k < 3; ++k) CHECK(l.uvs[f][k].y() == doctest::Approx(0.5 - l.corner(f, k).z()));
  }
  CHECK(area == doctest::Approx(1.5).epsilon(1e-12));
  CHECK_THROWS_AS(load_mesh(write_text(d + "/bowtie.obj", plane_obj("f 1/1 3/3 2/2 4/4\n"))), InputError);
}

TEST_CASE("a quad, a convex n-gon and a concave face render as their triangles do, in both mappings") {
  const std::string d = test::temp_folder("polygon-renders");
  struct Case {
    const char* name;
    std::string polygon, triangles;
  };
  // The triangles given in the file are the ones splat cuts the polygon into (the quad, the
  // pentagon's fan), or another cut of the same face (the L): the same pixels then map through
  // the same plane and UVs, so the renders agree to rounding.
  const std::vector<Case> cases = {
      {"quad", "f 1/1 2/2 3/3 4/4\n", "f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n"},
      {"pentagon", "f 1/1 8/8 2/2 3/3 4/4\n", "f 1/1 8/8 2/2\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n"},
      {"l", "f 5/5 2/2 3/3 4/4 7/7 6/6\n", "f 5/5 2/2 3/3\nf 5/5 3/3 6/6\nf 6/6 3/3 4/4\nf 6/6 4/4 7/7\n"},
  };
  for (const Case& c : cases)
    for (const Mapping mapping : {Mapping::backward, Mapping::forward}) {
      CAPTURE(c.name);
      CAPTURE(to_string(mapping));
      const SceneRender a =
          render_obj(write_text(d + "/" + c.name + "-polygon.obj", plane_obj(c.polygon)), mapping);
      const SceneRender b =
          render_obj(write_text(d + "/" + c.name + "-triangles.obj", plane_obj(c.triangles)), mapping);
      size_t covered = 0;
      for (size_t i = 0; i < a.color.pixel_count(); ++i) covered += a.color.data()[i].a > 0.5f;
      CHECK(covered > 1500);  // the face fills a good part of the view
      // Tolerance: a different cut of one plane changes only rounding at the inner edges.
      CHECK(test::max_abs_diff(a.color, b.color) < (std::string(c.name) == "l" ? 1e-4 : 1e-7));
    }
}

TEST_CASE("PLY UVs as u v, s t or MeshLab's texture_u texture_v give the same mesh, ASCII and binary") {
  const std::string d = test::temp_folder("ply-uv");
  auto ply = [&](const std::string& name, const std::string& u, const std::string& v, bool binary) {
    std::string header = fmt::format(
        "ply\nformat {} 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
        "property float {}\nproperty float {}\nelement face 1\nproperty list uchar int vertex_indices\n"
        "end_header\n",
        binary ? "binary_little_endian" : "ascii", u, v);
    const float vertices[4][5] = {
        {-1, 0, -1, 0, 0}, {1, 0, -1, 1, 0}, {1, 0, 1, 1, 0.5f}, {-1, 0, 1, 0, 0.5f}};
    std::ofstream out(d + "/" + name, std::ios::binary);
    out << header;
    if (binary) {
      out.write(reinterpret_cast<const char*>(vertices), sizeof vertices);
      const unsigned char n = 4;
      const int32_t face[4] = {0, 1, 2, 3};
      out.write(reinterpret_cast<const char*>(&n), 1);
      out.write(reinterpret_cast<const char*>(face), sizeof face);
    } else {
      for (const auto& p : vertices) out << fmt::format("{} {} {} {} {}\n", p[0], p[1], p[2], p[3], p[4]);
      out << "4 0 1 2 3\n";
    }
    return d + "/" + name;
  };
  for (bool binary : {false, true}) {
    CAPTURE(binary);
    const TriangleMesh uv = load_mesh(ply("uv.ply", "u", "v", binary));
    const TriangleMesh st = load_mesh(ply("st.ply", "s", "t", binary));
    const TriangleMesh meshlab = load_mesh(ply("meshlab.ply", "texture_u", "texture_v", binary));
    REQUIRE(uv.face_count() == 2);
    REQUIRE(meshlab.has_uvs());
    CHECK(meshlab.uvs == uv.uvs);
    CHECK(st.uvs == uv.uvs);
    for (size_t f = 0; f < 2; ++f)
      for (int k = 0; k < 3; ++k) {
        CHECK(uv.uvs[f][k].x() == doctest::Approx((uv.corner(f, k).x() + 1) / 2));
        CHECK(uv.uvs[f][k].y() == doctest::Approx((uv.corner(f, k).z() + 1) / 4));
      }
  }
}

TEST_SUITE_END();
