/// mesh/: shapes, UVs, loading, validation.

#include <doctest/doctest.h>

#include <algorithm>
#include <fstream>

#include "core/base/error.hpp"
#include "helpers.hpp"
#include "mesh/data/connectivity.hpp"
#include "mesh/io/load.hpp"
#include "mesh/io/point_cloud.hpp"
#include "mesh/shape/shapes.hpp"
#include "mesh/shape/uv.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

namespace {
TriangleMesh shape(const std::string& spec) {
  return std::move(*shape_registry().create(spec, "test"));
}
}  // namespace

TEST_CASE("the plane lies in x-z with normal +y, u along +x and v along +z over [0, 1]") {
  TriangleMesh p = shape("plane:size=[4,2],segments=[2,1]");
  CHECK(p.face_count() == 4);
  for (size_t f = 0; f < p.face_count(); ++f) {
    const Vec3 g = (p.corner(f, 1) - p.corner(f, 0)).cross(p.corner(f, 2) - p.corner(f, 0));
    CHECK(g.normalized().y() == doctest::Approx(1.0));
    for (int k = 0; k < 3; ++k) {
      const Vec3 pos = p.corner(f, k);
      CHECK(p.uvs[f][k].x() == doctest::Approx(pos.x() / 4 + 0.5));
      CHECK(p.uvs[f][k].y() == doctest::Approx(pos.z() / 2 + 0.5));
      CHECK(pos.y() == 0.0);
    }
  }
}

TEST_CASE("every shape is closed where it should be and wound outwards") {
  for (const std::string name : {"sphere", "torus", "cylinder", "cube"}) {
    CAPTURE(name);
    TriangleMesh m = shape(name);
    CHECK(m.face_count() > 10);
    double signed_volume = 0;
    for (size_t f = 0; f < m.face_count(); ++f) {
      const Vec3 a = m.corner(f, 0), b = m.corner(f, 1), c = m.corner(f, 2);
      signed_volume += a.dot(b.cross(c)) / 6;
      // Corner normals agree with the winding.
      CHECK((b - a).cross(c - a).dot(m.normals[f][0] + m.normals[f][1] + m.normals[f][2]) > 0);
    }
    if (name == "sphere") CHECK(signed_volume == doctest::Approx(4.0 / 3 * M_PI).epsilon(0.01));
    if (name == "cube") CHECK(signed_volume == doctest::Approx(8.0).epsilon(1e-9));
    if (name == "torus")
      CHECK(signed_volume == doctest::Approx(2 * M_PI * M_PI * 1 * 0.35 * 0.35).epsilon(0.01));
  }
}

TEST_CASE("spherical and cylindrical UVs: no triangle spans more than half the texture across the seam") {
  for (UvSource source : {UvSource::spherical, UvSource::cylindrical}) {
    TriangleMesh m = shape("sphere:segments=[48,24]");
    generate_uvs(m, UvSpec{source, 1, Vec2(1, 1), Vec2(0, 0)});
    size_t straddling = 0;
    for (const auto& uv : m.uvs) {
      const double lo = std::min({uv[0].x(), uv[1].x(), uv[2].x()}),
                   hi = std::max({uv[0].x(), uv[1].x(), uv[2].x()});
      CHECK(hi - lo <= 0.5);
      straddling += hi >= 1.0;  // moved up by 1: the seam's triangles
    }
    CHECK(straddling >= 24);  // a whole column of triangles crosses the seam
  }
}

TEST_CASE("planar UVs project along the axis onto the bounding box, then scale and offset") {
  TriangleMesh m = shape("cube");
  generate_uvs(m, UvSpec{UvSource::planar, 1, Vec2(2, 1), Vec2(0.5, 0)});
  for (size_t f = 0; f < m.face_count(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Vec3 p = m.corner(f, k);
      CHECK(m.uvs[f][k].x() == doctest::Approx((p.x() + 1) / 2 * 2 + 0.5));
      CHECK(m.uvs[f][k].y() == doctest::Approx((p.z() + 1) / 2));
    }
}

TEST_CASE("an OBJ with per-corner UVs round-trips through OpenMesh, and validation counts bad faces") {
  const std::string d = test::temp_folder("obj");
  {
    std::ofstream obj(d + "/quad.obj");
    obj << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 2 2\n"
           "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n"
           "f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n"
           "f 1/5 2/5 1/5\n"   // an index repeated: degenerate
           "f 2/2 3/3 1/1\n";  // the first face again: duplicate
  }
  MeshReport report;
  TriangleMesh m = load_mesh(d + "/quad.obj", &report);
  CHECK(report.faces_read >= 3);
  CHECK(report.duplicate == 1);
  REQUIRE(m.face_count() == 2);
  REQUIRE(m.has_uvs());
  for (size_t f = 0; f < 2; ++f)
    for (int k = 0; k < 3; ++k) {
      const Vec3 p = m.corner(f, k);
      CHECK(m.uvs[f][k].x() == doctest::Approx(p.x()));  // vt i matches v i here
      CHECK(m.uvs[f][k].y() == doctest::Approx(p.y()));
      CHECK(m.normals[f][k].z() == doctest::Approx(1.0).epsilon(1e-9));  // computed: no vn in the file
    }
  CHECK_THROWS_WITH_AS(load_mesh(d + "/none.obj"), (d + "/none.obj: no such file").c_str(), InputError);
  { std::ofstream(d + "/empty.obj") << "v 0 0 0\n"; }
  CHECK_THROWS_AS(load_mesh(d + "/empty.obj"), InputError);
}

TEST_CASE("validation drops non-finite and zero-area faces") {
  TriangleMesh m;
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(2, 0, 0), Vec3(NAN, 0, 0)};
  m.faces = {{0, 1, 2}, {0, 1, 3}, {0, 1, 4}};
  MeshReport r = validate(m);
  CHECK(r.degenerate == 1);
  CHECK(r.non_finite == 1);
  CHECK(m.face_count() == 1);
}

TEST_CASE("validation keeps the first of faces with the same corners, in their order") {
  TriangleMesh m;
  // Vertices 3..5 copy 0..2: faces 2 and 4 are face 0 by position, faces 3 and 5 are face 1
  // with its corners rotated.
  m.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 0),
                 Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)};
  m.faces = {{0, 1, 2}, {1, 6, 2}, {4, 5, 3}, {2, 1, 6}, {3, 4, 5}, {6, 2, 1}};
  const MeshReport r = validate(m);
  CHECK(r.duplicate == 4);
  REQUIRE(m.face_count() == 2);
  CHECK(m.faces[0] == std::array<int, 3>{0, 1, 2});
  CHECK(m.faces[1] == std::array<int, 3>{1, 6, 2});
}

TEST_CASE("OFF, STL and PLY files load through OpenMesh") {
  const std::string d = test::temp_folder("formats");
  std::ofstream(d + "/t.off") << "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";
  std::ofstream(d + "/t.stl")
      << "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\n"
         "endloop\nendfacet\nendsolid t\n";
  std::ofstream(d + "/t.ply")
      << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
         "property float z\nproperty float u\nproperty float v\nelement face 1\n"
         "property list uchar int vertex_indices\nend_header\n0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n3 0 1 2\n";
  CHECK(load_mesh(d + "/t.off").face_count() == 2);
  CHECK(load_mesh(d + "/t.stl").face_count() == 1);
  const TriangleMesh ply = load_mesh(d + "/t.ply");
  CHECK(ply.face_count() == 1);
  std::ofstream(d + "/bad.off") << "OFF\n4 2 0\n0 0 0\n";
  CHECK_THROWS_AS(load_mesh(d + "/bad.off"), InputError);
}

TEST_CASE(
    "a PLY header line of no keyword (an exporter's 'Created by ...') is skipped, as other readers do") {
  const std::string d = test::temp_folder("ply-created");
  std::ofstream(d + "/t.ply")
      << "ply\nformat ascii 1.0\nCreated by SomeExporter 2.1 element\nelement vertex 3\nproperty float x\n"
         "property float y\nproperty float z\nproperty float u\nproperty float v\nelement face 1\n"
         "property list uchar int vertex_indices\nend_header\n0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 1\n3 0 1 2\n";
  const TriangleMesh m = load_mesh(d + "/t.ply");
  REQUIRE(m.face_count() == 1);
  CHECK(m.has_uvs());  // nothing after the line is lost
  CHECK(m.corner(0, 1).x() == doctest::Approx(1));
  const PointCloud c = read_point_cloud(d + "/t.ply");
  CHECK(c.size() == 3);
  // A line that is no word at all is still refused, with its place.
  std::ofstream(d + "/bad.ply") << "ply\nformat ascii 1.0\n1 2 3\nelement vertex 0\nend_header\n";
  CHECK_THROWS_WITH_AS(load_mesh(d + "/bad.ply"), doctest::Contains("bad.ply:3"), InputError);
}

TEST_CASE("a binary PLY whose end_header line ends in CR LF is read at the right bytes") {
  const std::string d = test::temp_folder("ply-crlf");
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\r\n";
  for (float v : {0.f, 0.f, 0.f, 2.f, 0.f, 0.f, 0.f, 3.f, 0.f})
    ply.append(reinterpret_cast<const char*>(&v), 4);
  ply += '\3';
  for (int32_t i : {0, 1, 2}) ply.append(reinterpret_cast<const char*>(&i), 4);
  std::ofstream(d + "/t.ply", std::ios::binary) << ply;
  const TriangleMesh m = load_mesh(d + "/t.ply");
  REQUIRE(m.face_count() == 1);
  CHECK(m.corner(0, 1).x() == doctest::Approx(2));
  CHECK(m.corner(0, 2).y() == doctest::Approx(3));
}

TEST_CASE("a PLY with a comment or a line of no keyword before its format line is read") {
  // OpenMesh reads the two words after "ply" as the format: such a file was refused as "not a
  // valid ... PLY", or, where the line's third word is no number, read without end (fuzzing).
  const std::string d = test::temp_folder("ply-format-second");
  const std::string rest =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n0 0 0\n2 0 0\n0 3 0\n3 0 1 2\n";
  std::ofstream(d + "/comment.ply") << "ply\ncomment made by hand\nformat ascii 1.0\n" << rest;
  std::ofstream(d + "/words.ply") << "ply\nascii OOOO 1.0\nformat ascii 1.0\n" << rest;
  for (const char* f : {"/comment.ply", "/words.ply"}) {
    CAPTURE(std::string(f));
    const TriangleMesh m = load_mesh(d + f);
    REQUIRE(m.face_count() == 1);
    CHECK(m.corner(0, 1).x() == doctest::Approx(2));
    CHECK(m.corner(0, 2).y() == doctest::Approx(3));
  }
}

TEST_CASE("a UTF-16 mesh file, and a mesh file of points alone, are refused with what to do") {
  const std::string d = test::temp_folder("mesh-refusals");
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::string le = "\xFF\xFE", le_bare;  // with its byte order mark, and without
  for (char c : obj) le += c, le += '\0', le_bare += c, le_bare += '\0';
  std::ofstream(d + "/bom.obj", std::ios::binary) << le;
  std::ofstream(d + "/bare.obj", std::ios::binary) << le_bare;
  for (const char* f : {"/bom.obj", "/bare.obj"})
    CHECK_THROWS_WITH_AS(load_mesh(d + f),
                         doctest::Contains("UTF-16 text: splat reads mesh files as ASCII or UTF-8"),
                         InputError);
  std::ofstream(d + "/points.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  std::ofstream(d + "/points.ply") << "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                                      "property float y\nproperty float z\nend_header\n0 0 0\n1 0 0\n";
  CHECK_THROWS_WITH_AS(load_mesh(d + "/points.obj"),
                       doctest::Contains("3 vertices and no faces: a point cloud"), InputError);
  CHECK_THROWS_WITH_AS(load_mesh(d + "/points.ply"), doctest::Contains("\"points\""), InputError);
  std::ofstream(d + "/t.obj") << obj;  // the same text as UTF-8 reads
  CHECK(load_mesh(d + "/t.obj").face_count() == 1);
}

TEST_CASE("transforms apply scale, then rotations about x, y, z in that order, then translation") {
  TriangleMesh m;
  m.positions = {Vec3(0, 1, 0)};
  m.normals = {{Vec3(0, 1, 0), Vec3(0, 1, 0), Vec3(0, 1, 0)}};
  transform(m, 2.0, Vec3(90, 90, 0), Vec3(1, 2, 3));
  // Rx(90): (0, 2, 0) -> (0, 0, 2); then Ry(90): (0, 0, 2) -> (2, 0, 0); then + (1, 2, 3).
  CHECK((m.positions[0] - Vec3(3, 2, 3)).norm() < 1e-12);
  CHECK((m.normals[0][0] - Vec3(1, 0, 0)).norm() < 1e-12);
}

TEST_CASE("closed meshes are told from open ones, across UV seams") {
  // The sphere's and torus's seams split vertices (one copy per side, at positions equal only
  // to rounding): they are closed all the same. A cylinder without caps and a plane are open.
  CHECK(is_closed(shape("sphere")));
  CHECK(is_closed(shape("torus")));
  CHECK(is_closed(shape("cube")));
  CHECK_FALSE(is_closed(shape("cylinder")));
  CHECK_FALSE(is_closed(shape("plane")));
  TriangleMesh t = shape("sphere");
  t.faces.pop_back();  // a hole
  CHECK_FALSE(is_closed(t));
}

TEST_CASE("sheet_flips orients each sheet as most of its area is wound, across seams") {
  // Consistently wound shapes keep their winding; the sphere's seam splits vertices.
  for (const char* name : {"sphere", "cylinder", "plane:segments=[4,4]", "cube"}) {
    const std::vector<uint8_t> f = sheet_flips(shape(name));
    CHECK(std::count(f.begin(), f.end(), 1) == 0);
  }
  // Every third face of a cylinder turned: exactly those are flipped, the rest keep theirs.
  TriangleMesh c = shape("cylinder:segments=[32,2]");
  for (size_t i = 1; i < c.face_count(); i += 3) std::swap(c.faces[i][1], c.faces[i][2]);
  const std::vector<uint8_t> f = sheet_flips(c);
  for (size_t i = 0; i < c.face_count(); ++i) CHECK(f[i] == (i % 3 == 1));
  // A sphere wound wholly inwards keeps its winding: a sheet takes that of most of its area.
  TriangleMesh both = shape("sphere");
  for (auto& t : both.faces) std::swap(t[1], t[2]);
  const std::vector<uint8_t> g = sheet_flips(both);
  CHECK(std::count(g.begin(), g.end(), 1) == 0);
}

TEST_CASE(
    "open_edges: a quad's diagonal runs on, on shared or copied vertices, and a crease or a UV seam bounds") {
  // Two triangles (0 1 2) and (0 2 3) of the unit square: their edge 2 and edge 0 are the diagonal.
  TriangleMesh q;
  q.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)};
  q.faces = {{0, 1, 2}, {0, 2, 3}};
  q.uvs = {{Vec2(0, 0), Vec2(1, 0), Vec2(1, 1)}, {Vec2(0, 0), Vec2(1, 1), Vec2(0, 1)}};
  CHECK(open_edges(q) == std::vector<uint8_t>{7 & ~4, 7 & ~1});
  // The second triangle on copies of its corners (as STL and unjoined exports write them): the
  // same edge by its corners' places.
  TriangleMesh copied = q;
  copied.positions.insert(copied.positions.end(), {Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)});
  copied.faces[1] = {4, 5, 6};
  CHECK(open_edges(copied) == std::vector<uint8_t>{7 & ~4, 7 & ~1});
  // Folded along the diagonal, or with the second triangle's UVs moved (a seam): the diagonal bounds.
  TriangleMesh folded = copied;
  folded.positions[6] = Vec3(0, 1, 0.5);
  CHECK(open_edges(folded) == std::vector<uint8_t>{7, 7});
  TriangleMesh seam = copied;
  seam.uvs[1] = {Vec2(0, 0.5), Vec2(1, 1.5), Vec2(0, 1.5)};
  CHECK(open_edges(seam) == std::vector<uint8_t>{7, 7});
  // A mesh without UVs has no lattice to run on: every edge bounds.
  TriangleMesh bare = q;
  bare.uvs.clear();
  CHECK(open_edges(bare) == std::vector<uint8_t>{7, 7});
}

TEST_SUITE_END();
