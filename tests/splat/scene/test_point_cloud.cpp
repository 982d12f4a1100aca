/// Surfel clouds read from PLY, XYZ and OBJ files (mesh/io/point_cloud.hpp): the properties each format
/// holds, the estimates of what it lacks, and the one-line refusal of what cannot be a cloud.

#include <doctest/doctest.h>

#include <bit>
#include <cstring>
#include <fstream>
#include <numeric>

#include "core/base/error.hpp"
#include "core/image/color.hpp"
#include "helpers.hpp"
#include "mesh/io/load.hpp"
#include "mesh/io/point_cloud.hpp"
#include "mesh/lod/surfel_tree.hpp"
#include "splat/reference/reference.hpp"
#include "splat/render/render_scene.hpp"
#include "splat/scene/scene.hpp"
#include "splat/scene/scene_boundary.hpp"
#include "splat/scene/scene_points.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

namespace {

std::string write_text(const std::string& name, const std::string& text) {
  const std::string path = test::temp_folder("point-cloud") + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

const char* const kAsciiHeader =
    "ply\nformat ascii 1.0\ncomment three surfels\nelement vertex 3\nproperty float x\nproperty float y\n"
    "property float z\nproperty float nx\nproperty float ny\nproperty float nz\nproperty uchar red\n"
    "property uchar green\nproperty uchar blue\nproperty float radius\nend_header\n";
const char* const kAsciiBody = "0 0 0 0 0 2 255 128 0 0.5\n1 0 0 0 0 1 0 0 0 0.25\n0 1 0 1 0 0 10 20 30 1\n";

// The three surfels of kAsciiBody as a binary PLY of the given byte order, doubles for x y z.
std::string binary_ply(bool big) {
  std::string s = fmt::format(
      "ply\nformat binary_{}_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
      "property double z\nproperty float nx\nproperty float ny\nproperty float nz\nproperty uchar red\n"
      "property uchar green\nproperty uchar blue\nproperty float radius\nend_header\n",
      big ? "big" : "little");
  auto put = [&](auto v) {
    char b[sizeof(v)];
    std::memcpy(b, &v, sizeof(v));
    if (big != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof(v));
    s.append(b, sizeof(v));
  };
  const double xyz[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const float n[3][3] = {{0, 0, 2}, {0, 0, 1}, {1, 0, 0}}, r[3] = {0.5f, 0.25f, 1};
  const unsigned char c[3][3] = {{255, 128, 0}, {0, 0, 0}, {10, 20, 30}};
  for (int i = 0; i < 3; ++i) {
    for (double v : xyz[i]) put(v);
    for (float v : n[i]) put(v);
    for (unsigned char v : c[i]) put(v);
    put(r[i]);
  }
  return s;
}

std::string error_of(const std::string& path) {
  try {
    read_point_cloud(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a PLY cloud's positions, normals, sRGB colors and radii, ASCII and binary alike") {
  PointCloudReport report;
  const PointCloud a = read_point_cloud(write_text("a.ply", std::string(kAsciiHeader) + kAsciiBody), &report);
  REQUIRE(a.size() == 3);
  CHECK(report.format == "ply ascii");
  CHECK(report.normals == "file");
  CHECK(report.colors == "uchar, sRGB");
  CHECK(report.radii == "radius");
  CHECK(a.position[1] == Vec3(1, 0, 0));
  CHECK(a.normal[0] == Vec3(0, 0, 1));  // normalized
  CHECK(a.color[0].x() == 1.0f);
  CHECK(a.color[0].y() == doctest::Approx(srgb_to_linear(128.0f / 255)).epsilon(1e-6));
  CHECK(a.color[0].y() == doctest::Approx(0.2158).epsilon(1e-3));  // decoded, not 0.502
  CHECK(a.radius[2] == 1.0);
  for (const bool big : {false, true}) {
    CAPTURE(big);
    const PointCloud b = read_point_cloud(write_text(big ? "be.ply" : "le.ply", binary_ply(big)), &report);
    CHECK(report.format == (big ? "ply binary_big_endian" : "ply binary_little_endian"));
    REQUIRE(b.size() == 3);
    for (size_t i = 0; i < 3; ++i) {
      CHECK(b.position[i] == a.position[i]);
      CHECK((b.normal[i] - a.normal[i]).norm() < 1e-7);
      CHECK(b.color[i] == a.color[i]);
      CHECK(b.radius[i] == a.radius[i]);
    }
  }
}

TEST_CASE("an OBJ's points: vertices with sRGB colors, normals one per vertex, p elements choosing them") {
  const std::string path = write_text("points.obj",
                                      "# three points\nmtllib none.mtl\no cloud\n"
                                      "v 0 0 0 1 0.5 0\nv 1 0 0 0 0 0\nv 0 1 0 0.25 0.5 1\n"
                                      "vn 0 0 2\nvn 0 0 1\nvn 1 0 0\n");
  PointCloudReport report;
  const PointCloud c = read_point_cloud(path, &report);
  REQUIRE(c.size() == 3);
  CHECK(report.format == "obj");
  CHECK(report.normals == "file");
  CHECK(report.colors == "float, sRGB");
  CHECK(c.position[2].isApprox(Vec3(0, 1, 0)));
  CHECK(c.normal[0].isApprox(Vec3(0, 0, 1)));
  CHECK(c.normal[2].isApprox(Vec3(1, 0, 0)));
  CHECK(c.color[0].x() == doctest::Approx(1).epsilon(1e-6));
  CHECK(c.color[0].y() == doctest::Approx(srgb_to_linear(0.5f)).epsilon(1e-6));  // 0.214
  CHECK(c.color[2].x() == doctest::Approx(srgb_to_linear(0.25f)).epsilon(1e-6));
  CHECK(c.radius[0] > 0);  // from the spacing
  // `p` elements pick the points, 1-based or counted back from the last vertex; a file without
  // colors or normals is white, with normals estimated.
  const std::string picked =
      write_text("picked.obj", "v 0 0 0\nv 9 9 9\nv 1 0 0\nv 0 1 0\nv 1 1 0\np 1 -3\np -2 5\n");
  const PointCloud p = read_point_cloud(picked, &report);
  REQUIRE(p.size() == 4);
  CHECK(p.position[1].isApprox(Vec3(1, 0, 0)));
  CHECK(p.position[2].isApprox(Vec3(0, 1, 0)));
  CHECK(p.position[3].isApprox(Vec3(1, 1, 0)));
  CHECK(report.normals.find("estimated") == 0);
  CHECK(std::abs(p.normal[0].z()) == doctest::Approx(1).epsilon(1e-9));
  CHECK(p.color[3] == Vec3f(1, 1, 1));
}

TEST_CASE("float colors are linear, and a cloud without colors is white") {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\nproperty float psz\n";
  PointCloudReport report;
  const PointCloud c = read_point_cloud(
      write_text("f.ply", head + "property float red\nproperty float green\nproperty float blue\nend_header\n"
                                 "0 0 0 0 1 0 0.1 0.5 0.25 2\n"),
      &report);
  CHECK(report.colors == "float, linear");
  CHECK(report.radii == "psz");
  CHECK(c.color[0] == Vec3f(0.5f, 0.25f, 2.0f));
  const PointCloud w = read_point_cloud(write_text("w.ply", head + "end_header\n0 0 0 0 1 0 0.1\n"), &report);
  CHECK(report.colors == "white");
  CHECK(w.color[0] == Vec3f(1, 1, 1));
}

TEST_CASE("normals estimated from the neighbours lie along a sphere's radius, all outwards") {
  // 2,000 points of a unit sphere (a Fibonacci lattice, spacing about 0.08), no normals.
  std::string xyz;
  const int n = 2000;
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (2 * i + 1.0) / n, r = std::sqrt(1 - z * z), a = i * M_PI * (3 - std::sqrt(5.0));
    p.emplace_back(r * std::cos(a), r * std::sin(a), z);
    xyz += fmt::format("{:.9f} {:.9f} {:.9f}\n", p.back().x(), p.back().y(), p.back().z());
  }
  PointCloudReport report;
  const PointCloud c = read_point_cloud(write_text("sphere.xyz", xyz), &report);
  CHECK(report.format == "xyz");
  CHECK(report.normals == "estimated (k = 12)");
  CHECK(report.radii == "spacing (k = 12)");
  double worst = 1, inward = 0;
  for (int i = 0; i < n; ++i) {
    const double d = c.normal[i].dot(p[i].normalized());
    worst = std::min(worst, std::abs(d));
    inward += d < 0;
  }
  CHECK(worst > std::cos(5 * M_PI / 180));  // within 5 degrees of the radius
  CHECK(inward == 0);                       // one orientation, outwards
  // The spacing: a Fibonacci sphere of n points is nearly hexagonal, sqrt(4 pi / n) = 0.079 the
  // side of a point's area; its 12th nearest lies 2.0 of that away (a hexagonal lattice's, sqrt(3)
  // spacings of 1.07 sides: 1.86). The areas sum to the sphere's, 4 pi, within 2%.
  const double side = std::sqrt(4 * M_PI / n);
  double mean = 0, area = 0;
  for (double r : c.radius) mean += r / n;
  for (double a : c.area) area += a;
  MESSAGE("Fibonacci sphere: mean radius " << mean / side << " sides, area " << area / (4 * M_PI)
                                           << " of 4 pi");
  CHECK(std::abs(mean / side - 2.0) < 0.05);
  CHECK(std::abs(area / (4 * M_PI) - 1) < 0.02);
}

TEST_CASE("the bunny's vertices get normals that agree with its faces, all turned outwards") {
  // The Stanford bunny of glmark2-data, 34,835 vertices without normals, as a cloud: each
  // estimated normal against its vertex's area-weighted face normal (the mesh winds outwards).
  const TriangleMesh mesh = load_mesh("/usr/share/glmark2/models/bunny.obj");
  std::vector<Vec3> face_normal(mesh.positions.size(), Vec3::Zero());
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    const Vec3 n = (mesh.corner(f, 1) - mesh.corner(f, 0)).cross(mesh.corner(f, 2) - mesh.corner(f, 0));
    for (int k = 0; k < 3; ++k) face_normal[mesh.faces[f][k]] += n;
  }
  const std::vector<Vec3> n = estimate_normals(mesh.positions);
  size_t outwards = 0, within_20 = 0, used = 0;
  for (size_t i = 0; i < n.size(); ++i) {
    if (face_normal[i].norm() == 0) continue;  // a vertex no face uses
    const double d = n[i].dot(face_normal[i].normalized());
    ++used, outwards += d > 0, within_20 += std::abs(d) > std::cos(20 * M_PI / 180);
  }
  REQUIRE(used > 34000);
  MESSAGE(fmt::format("bunny: {} of {} normals outwards, {} within 20 degrees", outwards, used, within_20));
  CHECK(outwards == used);
  CHECK(within_20 >= 0.99 * used);
}

TEST_CASE("surfels from a textured mesh: one a vertex, outward normals, the texture's mean over each disc") {
  // A 64^2 checker of 16 checks (4 texels each) on a unit plane of 11 x 11 vertices, 0.1 (6.4
  // texels) apart.
  const Scene s = parse_scene_text(
      R"({"camera": {"eye": [0, 0, 3], "target": [0, 0, 0]},
          "objects": [{"mesh": {"shape": "plane", "size": [1, 1], "segments": [10, 10]},
                       "texture": {"procedural": "checker", "checks": 16, "size": [64, 64]}}]})",
      "points.json");
  const std::vector<SceneObject> objects = build_objects(s);
  const PointCloud c = surfels_from_object(objects[0]);
  REQUIRE(c.size() == 121);
  double mean = 0, spread = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    CHECK(c.normal[i].dot(objects[0].mesh.normals[0][0]) > 0.999);
    mean += c.color[i].x() / c.size();
  }
  for (size_t i = 0; i < c.size(); ++i) spread = std::max(spread, std::abs(c.color[i].x() - mean));
  // Inside, the 12th nearest at 0.2: the disc's diameter is 26 texels over checks of 4, so each
  // color is near the checker's mean, 0.5, not a check's 0 or 1.
  CHECK(c.radius[60] / 0.2 == doctest::Approx(1.0).epsilon(1e-6));
  CHECK(mean == doctest::Approx(0.5).epsilon(0.05));
  CHECK(spread < 0.2);
}

TEST_CASE("the shipped bunny cloud: no holes, the mesh's silhouette and shading, any thread count") {
  // scenes/bunny-points.json (the cloud `splat points` makes of bunny-text: one surfel a vertex,
  // radii the 12th neighbour's distance, the text's colors) splatted forward with ewa, against
  // the bunny mesh under a white texture rendered backward. The surfels' color is divided out:
  // the cloud rendered again unshaded gives each pixel's albedo, and lit / albedo its shading.
  const std::string scenes = std::string(SPLAT_SOURCE_DIR) + "/scenes/";
  const Scene cloud_scene = load_scene(scenes + "bunny-points.json", {});
  const Scene albedo_scene = load_scene(scenes + "bunny-points.json", {"shading.model=\"none\""});
  const Scene mesh_scene = load_scene(
      scenes + "bunny-text.json",
      {"objects.0.texture={\"procedural\": \"constant\", \"color\": [1, 1, 1]}", "render.filter=\"ewa\""});
  SceneRenderOptions o;
  o.quiet = true;
  const SceneRender mesh = render_scene(mesh_scene, Mapping::backward, o);
  const SceneRender albedo = render_scene(albedo_scene, Mapping::forward, o);
  o.threads = 1;
  const SceneRender one = render_scene(cloud_scene, Mapping::forward, o);
  o.threads = 2;
  const SceneRender cloud = render_scene(cloud_scene, Mapping::forward, o);
  CHECK(test::max_abs_diff(one.color, cloud.color) == 0.0);
  CHECK(one.weight == cloud.weight);
  CHECK(cloud.stats["objects"][0]["points"] == 34835);

  const int w = 512, h = 512;
  const std::vector<float> edge = depth_boundary_distance(mesh.depth, w, h);
  uint64_t both = 0, either = 0, interior = 0, holes = 0;
  double se = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      const bool m = std::isfinite(mesh.depth[i]), c = cloud.count[i] > 0 && cloud.weight[i] >= 0.5f;
      both += m && c, either += m || c;
      if (!m || edge[i] <= 4) continue;
      ++interior;
      holes += cloud.weight[i] < 0.5f;
      const float a = albedo.color.at(x, y).g;
      const double d = (a > 0.05f ? cloud.color.at(x, y).g / a : 0.0) - mesh.color.at(x, y).g;
      se += d * d;
    }
  const double iou = static_cast<double>(both) / either, psnr = 10 * std::log10(interior / se);
  MESSAGE(
      fmt::format("bunny cloud: coverage IoU {:.4f}; interior {} px, {} below weight 0.5, shading {:.2f} dB",
                  iou, interior, holes, psnr));
  CHECK(iou >= 0.97);
  CHECK(holes == 0);
  CHECK(psnr >= 26);
}

TEST_CASE(
    "the bunny's vertex cloud at the default filter keeps the mesh's silhouette: its kernel's unit is the "
    "spacing") {
  // scenes/bunny-points.json with jsinc, the tool's default filter: its kernel reaches 3 units,
  // a surfel's spacing (the square root of its area per point) where its radius (the 12th
  // neighbour's distance, some 2 spacings) was a halo of 3 radii. Coverage: pixels of weight
  // at least 1% (alpha's 0.01); the figures at 0.1% are printed beside.
  const std::string scenes = std::string(SPLAT_SOURCE_DIR) + "/scenes/";
  const Scene cloud_scene = load_scene(scenes + "bunny-points.json", {"render.filter=\"jsinc\""});
  const Scene mesh_scene = load_scene(
      scenes + "bunny-text.json", {"objects.0.texture={\"procedural\": \"constant\", \"color\": [1, 1, 1]}"});
  SceneRenderOptions o;
  o.quiet = true;
  const SceneRender mesh = render_scene(mesh_scene, Mapping::backward, o);
  const SceneRender cloud = render_scene(cloud_scene, Mapping::forward, o);
  auto iou = [&](float least, uint64_t* outside) {
    uint64_t both = 0, either = 0;
    *outside = 0;
    for (size_t i = 0; i < mesh.depth.size(); ++i) {
      const bool m = std::isfinite(mesh.depth[i]), c = cloud.count[i] > 0 && cloud.weight[i] >= least;
      both += m && c, either += m || c, *outside += c && !m;
    }
    return static_cast<double>(both) / either;
  };
  uint64_t outside = 0, outside_fine = 0;
  const double coverage = iou(0.01f, &outside), fine = iou(1e-3f, &outside_fine);
  MESSAGE(fmt::format(
      "bunny vertex cloud, jsinc: IoU {:.4f} at weight 0.01 ({} px outside the mesh), {:.4f} at 1e-3 "
      "({} px)",
      coverage, outside, fine, outside_fine));
  CHECK(coverage >= 0.97);
  CHECK(fine >= 0.95);  // the radius as the unit: 0.925
}

TEST_CASE("a points object takes no texture, and the renderers of meshes refuse it by name") {
  const std::string cloud = write_text("c.xyz", "0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n1 1 0 0 0 1\n");
  const std::string head = R"({"camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "width": 32, "height": 32},
                                "objects": [{"points": {"file": ")" +
                           cloud + "\"}";
  try {
    parse_scene_text(head + R"(, "texture": {"procedural": "checker"}}]})", "t.json");
    FAIL("a points object took a texture");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) ==
          "t.json:/objects/0/texture: a points object has no texture: its surfels carry their colors");
  }
  const Scene s = parse_scene_text(head + "}]}", "p.json");
  SceneRenderOptions o;
  o.quiet = true;
  try {
    render_scene(s, Mapping::backward, o);
    FAIL("backward mapping rendered a cloud");
  } catch (const UsageError& e) {
    CHECK(std::string(e.what()) ==
          "p.json:/objects/0/points: backward mapping renders meshes only: render the point cloud with "
          "--mapping forward");
  }
  const SceneRender r = render_scene(s, Mapping::forward, o);
  CHECK(r.stats["objects"][0]["points"] == 4);
  CHECK(r.stats["objects"][0]["radii"] == "spacing (k = 12)");
}

TEST_CASE("a cloud and a mesh hide one another, and the reference supersamples the cloud's discs") {
  // A white sphere's cloud (splat points of a 64 x 32 sphere) at the origin, a red plane facing
  // the camera at z = -0.5 behind it, and the same plane moved to z = +2, in front of it.
  const std::string camera =
      R"("camera": {"eye": [0, 0, 4], "target": [0, 0, 0], "fov_y_deg": 40, "width": 128, "height": 128},
         "shading": {"model": "none"}, "render": {"filter": "ewa"})";
  const Scene sphere = parse_scene_text(
      "{" + camera + R"(, "objects": [{"mesh": {"shape": "sphere", "radius": 1, "segments": [64, 32]},
          "uv": {"source": "spherical"}, "texture": {"procedural": "constant", "color": [1, 1, 1]}}]})",
      "sphere.json");
  const std::string cloud = test::temp_folder("cloud-and-mesh") + "/sphere.ply";
  write_point_cloud_ply(cloud, surfels_from_object(build_objects(sphere)[0]));
  auto scene = [&](double plane_z) {
    return parse_scene_text("{" + camera + R"(, "objects": [{"points": {"file": ")" + cloud + R"("}},
            {"mesh": {"shape": "plane", "size": [6, 6]}, "texture": {"procedural": "constant", "color": [1, 0, 0]},
             "transform": {"rotate_deg": [90, 0, 0], "translate": [0, 0, )" +
                                std::to_string(plane_z) + "]}}]}",
                            "mixed.json");
  };
  SceneRenderOptions o;
  o.quiet = true;
  const SceneRender behind = render_scene(scene(-0.5), Mapping::forward, o);
  const SceneRender front = render_scene(scene(2.0), Mapping::forward, o);
  const Rgba center = behind.color.at(64, 64), corner = behind.color.at(4, 4),
             hidden = front.color.at(64, 64);
  CHECK(center.g == doctest::Approx(1.0).epsilon(0.02));  // the cloud, in front of the plane
  CHECK(corner.r == doctest::Approx(1.0).epsilon(0.02));  // the plane around it
  CHECK(corner.g == doctest::Approx(0.0).epsilon(0.02));
  CHECK(hidden.g == doctest::Approx(0.0).epsilon(0.02));  // the plane, in front of the cloud
  CHECK(hidden.r == doctest::Approx(1.0).epsilon(0.02));
  // The reference of the cloud in front: its discs, white, where the splats are.
  ReferenceOptions ro;
  ro.spp = 4;
  ro.quiet = true;
  const ReferenceRender ref = render_reference(scene(-0.5), ro);
  CHECK(ref.color.at(64, 64).g == doctest::Approx(1.0).epsilon(0.02));
  CHECK(ref.color.at(4, 4).g == doctest::Approx(0.0).epsilon(0.02));
  CHECK(ref.covered[64 * 128 + 64] == 1);
}

TEST_CASE("radii and areas from the spacing of a square lattice: the 12th nearest, 2 h, and 1.01 h^2") {
  std::vector<Vec3> p;
  const double h = 0.1;
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) p.emplace_back(i * h, j * h, 0);
  const std::vector<double> r = estimate_radii(p);
  CHECK(r[10 * 20 + 10] / (2 * h) == doctest::Approx(1.0).epsilon(1e-9));
  // The 16th nearest at sqrt(5) h: pi 5 h^2 / 15.5, 1.01 h^2.
  CHECK(estimate_areas(p)[10 * 20 + 10] / (M_PI * 5 * h * h / 15.5) == doctest::Approx(1.0).epsilon(1e-9));
}

TEST_CASE("a written cloud reads back the same, to float precision and 8-bit sRGB") {
  PointCloud c;
  c.position = {Vec3(0.5, -1, 2), Vec3(3, 4, 5)};
  c.normal = {Vec3(0, 0, 1), Vec3(0.6, 0.8, 0)};
  c.color = {Vec3f(0.2158f, 1, 0), Vec3f(0.5f, 0.5f, 0.5f)};
  c.radius = {0.125, 2};
  const std::string path = test::temp_folder("point-cloud") + "/out.ply";
  write_point_cloud_ply(path, c);
  const PointCloud d = read_point_cloud(path);
  REQUIRE(d.size() == 2);
  for (size_t i = 0; i < 2; ++i) {
    CHECK((d.position[i] - c.position[i]).norm() < 1e-6);
    CHECK((d.normal[i] - c.normal[i]).norm() < 1e-6);
    CHECK((d.color[i] - c.color[i]).cwiseAbs().maxCoeff() < 0.01f);  // one 8-bit sRGB step
    CHECK(d.radius[i] == c.radius[i]);
  }
}

TEST_CASE("what cannot be a cloud is refused in one line that names the file and the vertex") {
  const std::string head = kAsciiHeader;
  const struct {
    const char* name;
    std::string text, message;
  } cases[] = {
      {"empty.ply",
       "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\n"
       "end_header\n",
       "the point cloud has no points"},
      {"nan.ply", head + "0 0 0 0 0 1 1 1 1 1\nnan 0 0 0 0 1 1 1 1 1\n0 1 0 1 0 0 1 1 1 1\n",
       "vertex 1: a coordinate that is not finite"},
      {"zero-normal.ply", head + "0 0 0 0 0 0 1 1 1 1\n", "vertex 0: a zero or non-finite normal"},
      {"negative-radius.ply", head + "0 0 0 0 0 1 1 1 1 1\n1 0 0 0 0 1 1 1 1 -0.5\n",
       "vertex 1: a radius (-0.5) that is not positive"},
      {"short.ply", head + "0 0 0 0 0 1 1 1 1 1\n1 0 0 0 0 1 1 1 1 1\n",
       "the PLY body ends at vertex 2 of the 3 its header counts"},
      {"short-binary.ply", binary_ply(false).substr(0, binary_ply(false).size() - 5),
       "the PLY body ends at vertex 2 of the 3 its header counts"},
      {"no-z.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n",
       "the vertex element has no x, y and z"},
      {"word.ply", head + "0 0 zero 0 0 1 1 1 1 1\n", "'zero' is not a number"},
      // found by fuzzing once lines of no keyword were skipped: a second header's vertices,
      // with other properties, were read after the first's
      {"two-vertex.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
       "element vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1 1 1\n",
       ":7: malformed PLY header: a second 'vertex' element"},
      {"two-format.ply", "ply\nformat ascii 1.0\nformat ascii 1.0\nelement vertex 0\nend_header\n",
       ":3: malformed PLY header: a second format line"},
      {"two.xyz", "0 0 0\n1 0 0\n", "2 point(s): too few to estimate normals from neighbours"},
      {"four.xyz", "0 0 0\n1 0 0 5\n", ":2: expected x y z or x y z nx ny nz, got 4 numbers"},
      {"cloud.txt", "0 0 0\n", "not a point cloud file (valid: .ply, .xyz, .obj)"},
      {"face.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
       ":4: a face: this file has faces or lines, which a \"mesh\" object reads"},
      {"normals.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvn 0 0 1\n",
       ":5: 2 normals for 3 vertices: without faces, normals pair with vertices in order only if one each"},
      {"point.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\np 1 4\n",
       ":4: point 4 names no vertex read so far (3 of them)"},
      // Past any integer: refused before it is converted (the fuzzer's find).
      {"huge-point.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\np 1e300\n",
       ":4: point 1e+300 names no vertex read so far (3 of them)"},
      {"fraction-point.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\np 1.5\n", ":4: point 1.5 names no vertex"},
      {"color.obj", "v 0 0 0 1 0 0\nv 1 0 0 0 2 0\n", ":2: a color component (2) outside [0, 1]"},
      {"half-colored.obj", "v 0 0 0 1 0 0\nv 1 0 0\n",
       ":2: a vertex without a color where the first had one"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.name);
    const std::string path = write_text(c.name, c.text);
    const std::string e = error_of(path);
    CHECK(e.find(path) == 0);  // the file, first
    CHECK(e.find(c.message) != std::string::npos);
    CHECK(e.find('\n') == std::string::npos);
  }
}

TEST_CASE("a cloud's tree: each level partitions the one below and keeps its area") {
  // A jittered 200 x 200 lattice on the unit square, spacing 0.005.
  PointCloud c;
  uint32_t state = 1;
  auto jitter = [&] { return ((state = state * 1664525u + 1013904223u) >> 8) / double(1 << 24) - 0.5; };
  for (int j = 0; j < 200; ++j)
    for (int i = 0; i < 200; ++i)
      c.position.emplace_back((i + 0.3 * jitter()) * 0.005, (j + 0.3 * jitter()) * 0.005, 0);
  c.normal.assign(c.size(), Vec3(0, 0, 1));
  c.color.assign(c.size(), Vec3f(0.5f, 0.25f, 1));
  c.radius = estimate_radii(c.position);
  c.area = estimate_areas(c.position);
  const SurfelTree t = build_surfel_tree(c);
  REQUIRE(t.level_count() >= 4);
  std::vector<uint32_t> seen(c.size(), 0);
  for (uint32_t i : t.leaf_order) ++seen[i];
  CHECK(std::count(seen.begin(), seen.end(), 1u) == static_cast<long>(c.size()));  // a permutation
  const double total = std::accumulate(c.area.begin(), c.area.end(), 0.0);
  for (int l = 1; l < t.level_count(); ++l) {
    CAPTURE(l);
    const PointCloud& level = t.levels[l - 1];
    const size_t below = l == 1 ? c.size() : t.levels[l - 2].size();
    // Each node's children are a range of the level below; the ranges cover it once.
    std::vector<std::pair<uint32_t, uint32_t>> ranges = t.children[l - 1];
    std::sort(ranges.begin(), ranges.end());
    uint32_t next = 0;
    bool partition = true;
    for (const auto& [first, last] : ranges) {
      partition = partition && first == next && last > first;
      next = last;
    }
    CHECK(partition);
    CHECK(next == below);
    // A node's area is its children's.
    const std::vector<double>& child_area = l == 1 ? c.area : t.levels[l - 2].area;
    double worst = 0;
    for (size_t i = 0; i < level.size(); ++i) {
      const auto [first, last] = t.children[l - 1][i];
      double sum = 0;
      for (uint32_t k = first; k < last; ++k) sum += child_area[l == 1 ? t.leaf_order[k] : k];
      worst = std::max(worst, std::abs(sum / level.area[i] - 1));
    }
    CHECK(worst < 1e-9);
    CHECK(level.size() * 3 <= below * 2);  // each level at most two thirds of the one below
    const double sum = std::accumulate(level.area.begin(), level.area.end(), 0.0);
    CHECK(std::abs(sum / total - 1) < 1e-9);
    double color_error = 0;  // a mean of equal colors, to float rounding
    for (size_t i = 0; i < level.size(); ++i)
      color_error =
          std::max(color_error, double((level.color[i] - Vec3f(0.5f, 0.25f, 1)).cwiseAbs().maxCoeff()));
    CHECK(color_error < 1e-6);
  }
}

TEST_CASE("the level of detail merges a cloud much denser than the pixels, and keeps its image") {
  // The bunny's faces sampled at 4 points each (278,664 points, 8 a vertex), splatted at 12 x 12
  // pixels: some 2,000 surfels a pixel, with the level of detail and without.
  const TriangleMesh mesh = load_mesh("/usr/share/glmark2/models/bunny.obj");
  PointCloud c;
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    const Vec3 a = mesh.corner(f, 0), b = mesh.corner(f, 1), d = mesh.corner(f, 2);
    const Vec3 cross = (b - a).cross(d - a);
    if (!(cross.norm() > 1e-12)) continue;  // the bunny has degenerate faces: no points there
    const Vec3 n = cross.normalized();
    const Vec3 weights[4] = {Vec3(1, 1, 1) / 3, Vec3(4, 1, 1) / 6, Vec3(1, 4, 1) / 6, Vec3(1, 1, 4) / 6};
    for (const Vec3& w : weights) {
      c.position.push_back(w.x() * a + w.y() * b + w.z() * d);
      c.normal.push_back(n);
    }
  }
  const std::string file = test::temp_folder("cloud-lod") + "/dense.ply";
  c.color.assign(c.size(), Vec3f(1, 1, 1));
  c.radius = estimate_radii(c.position);
  write_point_cloud_ply(file, c);
  auto render = [&](int size, const char* levels) {
    const Scene s = parse_scene_text(
        fmt::format(R"({{"camera": {{"eye": [0.45, 0.5, 3.9], "target": [0.02, -0.06, 0], "width": {0},
                        "height": {0}}}, "render": {{"filter": "ewa", "forward_levels": "{1}"}},
                        "objects": [{{"points": {{"file": "{2}"}}}}]}})",
                    size, levels, file),
        "dense.json");
    SceneRenderOptions o;
    o.quiet = true;
    return render_scene(s, Mapping::forward, o);
  };
  const SceneRender lod = render(12, "auto"), flat = render(12, "level0");
  const double made = lod.stats["splats"].get<double>(), all = flat.stats["splats"].get<double>();
  // Inside the surface (both weights at least 0.8): at 12 x 12, the silhouette's pixels, where
  // normalize divides small sums, would be most of the picture.
  double se = 0;
  int inside = 0;
  for (size_t i = 0; i < lod.color.pixel_count(); ++i) {
    if (!(lod.weight[i] >= 0.8f && flat.weight[i] >= 0.8f)) continue;
    const double d = lod.color.data()[i].g - flat.color.data()[i].g;
    se += d * d, ++inside;
  }
  const double psnr = 10 * std::log10(inside / std::max(se, 1e-30));
  MESSAGE(
      fmt::format("dense cloud at 12^2: {} splats with the level of detail, {} without, {:.2f} dB apart over "
                  "{} inside pixels, by level {}",
                  made, all, psnr, inside, lod.stats["objects"][0]["samples_by_level"].dump()));
  CHECK(inside >= 30);
  // About half: where two levels share a point both are splatted.
  CHECK(made < 0.55 * all);
  CHECK(psnr > 30);
}

TEST_CASE("the cloud's levels blend: no seam where the level changes, the weight as level 0's") {
  // A 4 x 16 checkered ground of 200 x 800 surfels (spacing 0.02, radii from it) to near the
  // horizon, at render.lod_footprint 0.5: levels 0 to 3 meet across the picture.
  PointCloud c;
  for (int j = 0; j < 800; ++j)
    for (int i = 0; i < 200; ++i) {
      const Vec3 p(-2 + 0.02 * (i + 0.5), 0, -14 + 0.02 * (j + 0.5));
      c.position.push_back(p);
      c.normal.emplace_back(0, 1, 0);
      const bool odd = (i / 25 + j / 25) % 2;
      c.color.push_back(odd ? Vec3f(0.8f, 0.6f, 0.05f) : Vec3f(0.02f, 0.05f, 0.35f));
    }
  c.radius = estimate_radii(c.position);
  const std::string file = test::temp_folder("cloud-seam") + "/ground.ply";
  write_point_cloud_ply(file, c);
  auto render = [&](const char* levels, int threads = 2) {
    const Scene s = parse_scene_text(
        fmt::format(
            R"({{"camera": {{"eye": [0, 2.2, 2.6], "target": [0, 0, -6], "fov_y_deg": 50, "width": 160,
                        "height": 120}}, "shading": {{"model": "none"}},
                        "render": {{"filter": "ewa", "forward_levels": "{}", "lod_footprint": 0.5}},
                        "objects": [{{"points": {{"file": "{}"}}}}]}})",
            levels, file),
        "ground.json");
    SceneRenderOptions o;
    o.quiet = true;
    o.threads = threads;
    return render_scene(s, Mapping::forward, o);
  };
  const SceneRender lod = render("auto"), flat = render("level0");
  // The tree's walk runs in parallel parts, handed on in order: the same image on one thread.
  const SceneRender one = render("auto", 1);
  CHECK(test::max_abs_diff(one.color, lod.color) == 0.0);
  CHECK(one.weight == lod.weight);
  const auto levels = lod.stats["objects"][0]["samples_by_level"];
  CHECK(levels.at(1).get<double>() > 10000);
  CHECK(levels.at(2).get<double>() > 1000);
  CHECK(levels.at(3).get<double>() > 10);
  // Each row's mean weight over the ground's inside (both weights at least 0.5) and its jump
  // from the row above: a level cut without a blend shows as a row off by 0.02 to 0.05 (0.07
  // row to row: a hard cut at the same footprint measured so), a blend follows level 0's own
  // ripple (0.020, the lattice beating with the pixels).
  const int w = lod.color.width(), h = lod.color.height();
  double lowest = 1e9, highest = 0, jump = 0, flat_jump = 0, previous = 0, flat_previous = 0;
  int rows = 0;
  for (int y = 0; y < h; ++y) {
    double sum = 0, flat_sum = 0;
    int n = 0;
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      if (!(lod.weight[i] >= 0.5f && flat.weight[i] >= 0.5f)) continue;
      sum += lod.weight[i], flat_sum += flat.weight[i], ++n;
    }
    if (n < 10) continue;
    const double mean = sum / n, flat_mean = flat_sum / n;
    lowest = std::min(lowest, mean), highest = std::max(highest, mean);
    if (rows++ > 0) {
      jump = std::max(jump, std::abs(mean - previous));
      flat_jump = std::max(flat_jump, std::abs(flat_mean - flat_previous));
    }
    previous = mean, flat_previous = flat_mean;
  }
  MESSAGE(
      fmt::format("ground cloud: {} splats with the levels {}, {} at level 0; rows' mean weight {:.3f} to "
                  "{:.3f}, largest jump between rows {:.4f} (level 0: {:.4f}) over {} rows",
                  lod.stats["splats"].get<double>(), levels.dump(), flat.stats["splats"].get<double>(),
                  lowest, highest, jump, flat_jump, rows));
  CHECK(rows > 60);
  CHECK(lowest > 0.98);
  CHECK(highest < 1.03);
  CHECK(jump < flat_jump + 0.005);
  CHECK(lod.stats["splats"].get<double>() < 0.7 * flat.stats["splats"].get<double>());
}

TEST_SUITE_END();
