/// Forward mapping at every scale (docs/forward.md, "Every scale"): the magnification series
/// from 1/16 to 16 texels a pixel against backward mapping, the spill past silhouettes, the
/// samples a covered pixel, UVs over +-1000 on wrap and constant materials, sliver UVs, and a
/// cloud's coverage at the default filter.

#include <doctest/doctest.h>

#include <fmt/format.h>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <map>
#include <tuple>

#include "helpers.hpp"
#include "splat/forward/splatter.hpp"
#include "splat/forward/surface_samples.hpp"
#include "splat/render/interior_agreement.hpp"
#include "splat/render/render_scene.hpp"
#include "splat/scene/scene.hpp"
#include "splat/scene/scene_boundary.hpp"
#include "splat/scene/scene_objects.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

namespace {

SceneRender render(const Scene& s, Mapping mapping, int threads = 0) {
  SceneRenderOptions o;
  o.quiet = true;
  o.threads = threads;
  return render_scene(s, mapping, o);
}

// The stated bound of docs/forward.md: samples a covered pixel of a textured face at the
// pyramid's default lod_footprint (8 texels a pixel at a level, 4 x as many at the finer of two
// sharing, plus the coarser's); a uniform face's lattice is about a pixel, 4 at the most.
constexpr double kTexturedSamplesPerPixel = 320;
constexpr double kUniformSamplesPerPixel = 4;

// A sphere with an N^2 checker in front of a plane with a (3 N / 2)^2 one, 480 x 360: at N = 16
// each texel covers 10 to 30 pixels, at N = 4096 a pixel some 16 texels.
Scene series_scene(int n) {
  return parse_scene_text(fmt::format(R"({{
    "camera": {{"eye": [0, 1.1, 2.6], "target": [0, 0.45, 0], "fov_y_deg": 45, "width": 480, "height": 360}},
    "background": [0.05, 0.05, 0.08],
    "shading": {{"model": "lambert", "light_dir": [0.3, 0.8, 0.5], "ambient": 0.3}},
    "objects": [
      {{"mesh": {{"shape": "plane", "size": [3, 3]}},
        "texture": {{"procedural": "checker", "size": [{0}, {0}]}}, "address": "clamp"}},
      {{"mesh": {{"shape": "sphere", "radius": 0.5}}, "transform": {{"translate": [0, 0.5, 0.4]}},
        "texture": {{"procedural": "checker", "size": [{1}, {1}]}}, "address": "wrap"}}]}})",
                                      n * 3 / 2, n),
                          "series.json");
}

// Of the image's pixels, the share the forward paints (|weight| >= min_weight, what normalize
// divides) more than `band` px outside the backward render's coverage, and the farthest one.
struct Spill {
  double share = 0, farthest = 0;
};
Spill spill(const SceneRender& f, const SceneRender& b, double band) {
  const int w = b.color.width(), h = b.color.height();
  // Both sides of a coverage edge are boundary pixels: a pixel d px from the coverage is d - 1
  // from the nearest outside one.
  const std::vector<float> edge = depth_boundary_distance(b.depth, w, h);
  Spill s;
  uint64_t n = 0;
  for (size_t i = 0; i < edge.size(); ++i) {
    if (std::isfinite(b.depth[i]) || !(f.count[i] > 0 && std::abs(f.weight[i]) >= 1e-3f)) continue;
    s.farthest = std::max(s.farthest, double(edge[i]) + 1);
    n += edge[i] + 1 > band;
  }
  s.share = double(n) / edge.size();
  return s;
}

double samples_per_covered_pixel(const SceneRender& f) {
  return f.stats["samples"].get<double>() / f.stats["pixels_covered"].get<double>();
}

}  // namespace

TEST_CASE(
    "the magnification series: forward agrees with backward inside from 16 pixels a texel to 16 texels "
    "a pixel, and spills no farther than 4 px") {
  for (const int n : {16, 64, 256, 1024, 4096}) {
    CAPTURE(n);
    const Scene s = series_scene(n);
    const SceneRender f = render(s, Mapping::forward), b = render(s, Mapping::backward);
    const InteriorAgreement a = interior_agreement(f, b);
    const Spill out = spill(f, b, 4);
    const double per_pixel = samples_per_covered_pixel(f);
    MESSAGE(
        fmt::format("{}^2 / {}^2: inside {:.2f} dB over {} px, weight within 0.05 of 1 on {:.2f}%; "
                    "painted past 4 px {:.4f}% (farthest {:.1f} px); {:.2f} samples a covered pixel, "
                    "levels {} and below 0 {}",
                    n, n * 3 / 2, a.psnr, a.pixels, 100 * a.weight_near_one, 100 * out.share, out.farthest,
                    per_pixel, f.stats["objects"][0]["samples_by_level"].dump(),
                    f.stats["objects"][0]["samples_below_level0"].dump()));
    REQUIRE(a.pixels > 50'000);
    CHECK(a.psnr >= 40);
    // Where texels of 1.4 to 2 px stay at level 0 (the 256^2 sphere), a texel's kernel of 6 px
    // spans several of the sphere's facets through its own face's plane: the weight is off by
    // more than 0.05 on 2.4% of the interior there, and normalize divides it out (48 dB).
    CHECK(a.weight_near_one >= 0.97);
    CHECK(out.share < 0.001);
    CHECK(per_pixel <= kTexturedSamplesPerPixel);
  }
  // The close-up, where the texels are magnified most: any thread count, the same bytes.
  const Scene s = series_scene(16);
  const SceneRender one = render(s, Mapping::forward, 1), two = render(s, Mapping::forward, 2);
  CHECK(test::max_abs_diff(one.color, two.color) == 0.0);
  CHECK(one.weight == two.weight);
  CHECK(one.stats["objects"][1]["samples_below_level0"].size() >= 3);  // levels -1 to -3 at least
}

TEST_CASE(
    "the magnified levels blend as the pyramid's: each sub-texel once, a parent's share and its "
    "children's summing to 1") {
  const SurfaceSamples samples = test::forward_samples(series_scene(16), "jsinc");
  // (face, texel, u, v) in level-0 texels: a face's magnified levels are its own (its band
  // depends on its edges), so a key holds the face.
  std::map<std::tuple<int32_t, float, float, float>, float> share;
  size_t twice = 0, out_of_range = 0;
  for (const Splat& k : samples.splats) {
    out_of_range += !(k.share > 0.0f && k.share <= 1.0f);
    twice += !share.emplace(std::make_tuple(k.face, k.texel, k.u * k.texel, k.v * k.texel), k.share).second;
  }
  CHECK(out_of_range == 0);
  CHECK(twice == 0);
  size_t pairs = 0;
  double worst = 0;
  for (const auto& [key, t] : share) {
    const auto [face, texel, u, v] = key;
    if (t >= 1.0f || texel >= 1) continue;  // a magnified parent sharing its point
    for (float du : {-0.25f, 0.25f})
      for (float dv : {-0.25f, 0.25f}) {
        const auto child = share.find(std::make_tuple(face, texel / 2, u + du * texel, v + dv * texel));
        if (child == share.end()) continue;
        ++pairs;
        worst = std::max(worst, std::abs(double(t) + child->second - 1));
      }
  }
  MESSAGE(fmt::format(
      "{} samples, {} magnified parent-child pairs sharing a point: shares sum to 1 within {:.3f}",
      samples.splats.size(), pairs, worst));
  CHECK(pairs > 10000);
  // Within the band of a face's edges (raw_level), the level runs back to 0 over R texels: up to
  // |lambda| / R levels a texel, so a parent's share and its child's, a quarter cell apart, may
  // differ from summing to 1 by more than over the pyramid's slow change (0.015).
  CHECK(worst < 0.1);
}

namespace {

// A model as 3ds Max exports it: UVs in world units, 100 repeats a unit, so +-1000 over a floor
// of 20 x 20 quads, three boxes, and Kd-only materials (each a uniform texture, wrapped).
std::string write_room(const std::string& d) {
  std::ofstream mtl(d + "/room.mtl");
  mtl << "newmtl floor\nKd 0.8 0.75 0.6\nnewmtl tile\nKd 0.3 0.35 0.5\nnewmtl box\nKd 0.7 0.2 0.15\n";
  std::ofstream obj(d + "/room.obj");
  obj << "mtllib room.mtl\n";
  int v = 0;
  auto quad = [&](const Vec3(&p)[4], int a, int b, const char* mat) {
    obj << "usemtl " << mat << "\n";
    for (const Vec3& q : p)
      obj << fmt::format("v {} {} {}\nvt {} {}\n", q.x(), q.y(), q.z(), 100 * q[a], 100 * q[b]);
    obj << fmt::format("f {0}/{0} {1}/{1} {2}/{2} {3}/{3}\n", v + 1, v + 2, v + 3, v + 4);
    v += 4;
  };
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) {
      const double x0 = -10 + i, z0 = -10 + j;
      quad({{x0, 0, z0}, {x0, 0, z0 + 1}, {x0 + 1, 0, z0 + 1}, {x0 + 1, 0, z0}}, 0, 2,
           (i + j) % 2 ? "floor" : "tile");
    }
  for (const auto& [x, z, h] : {std::tuple{-2.0, -3.0, 1.5}, {1.5, -1.0, 0.8}, {3.0, -5.0, 2.5}}) {
    const double s = 0.6;
    quad({{x - s, 0, z + s}, {x + s, 0, z + s}, {x + s, h, z + s}, {x - s, h, z + s}}, 0, 1, "box");
    quad({{x + s, 0, z + s}, {x + s, 0, z - s}, {x + s, h, z - s}, {x + s, h, z + s}}, 2, 1, "box");
    quad({{x - s, h, z + s}, {x + s, h, z + s}, {x + s, h, z - s}, {x - s, h, z - s}}, 0, 2, "box");
    quad({{x - s, 0, z - s}, {x - s, 0, z + s}, {x - s, h, z + s}, {x - s, h, z - s}}, 2, 1, "box");
    quad({{x + s, 0, z - s}, {x - s, 0, z - s}, {x - s, h, z - s}, {x + s, h, z - s}}, 0, 1, "box");
  }
  return d + "/room.obj";
}

Scene room_scene(const std::string& obj, const std::string& texture) {
  return parse_scene_text(fmt::format(R"({{
    "camera": {{"eye": [0, 3, 8], "target": [0, 0.5, -2], "fov_y_deg": 50, "width": 480, "height": 360}},
    "background": [0.6, 0.7, 0.9],
    "shading": {{"model": "lambert", "light_dir": [0.3, 0.8, 0.5], "ambient": 0.3}},
    "objects": [{{"mesh": {{"file": "{}"}}{}}}]}})",
                                      obj, texture),
                          obj + ".json");
}

}  // namespace

TEST_CASE(
    "UVs over +-1000 on wrap: constant materials make about a sample a covered pixel, a wrapped "
    "texture a bounded number, and both agree with backward inside") {
  const std::string obj = write_room(test::temp_folder("every-scale-room"));
  // Kd alone: a uniform texture a material, sampled on the faces' own charts.
  const Scene constant = room_scene(obj, "");
  const SceneRender f = render(constant, Mapping::forward), b = render(constant, Mapping::backward);
  const InteriorAgreement a = interior_agreement(f, b);
  MESSAGE(
      fmt::format("constant materials: {:.2f} samples a covered pixel, inside {:.2f} dB, weight within 0.05 "
                  "of 1 on {:.2f}%",
                  samples_per_covered_pixel(f), a.psnr, 100 * a.weight_near_one));
  CHECK(samples_per_covered_pixel(f) <= kUniformSamplesPerPixel);
  CHECK(a.psnr >=
        30);  // the materials' seams leak within the kernel's reach; the interior band does not exclude them
  CHECK(a.weight_near_one >= 0.95);
  // One texture over all of it, wrapped 100 times a unit: past one repeat a pixel its samples
  // are the mean's, as a uniform texture's; and a checker of 8-texel squares is its mean from
  // level 4 (Texture::first_constant_level), not only from its top, level 6 (90 samples a pixel).
  const Scene checker =
      room_scene(obj, R"(, "texture": {"procedural": "checker", "size": [64, 64]}, "address": "wrap")");
  const SceneRender fc = render(checker, Mapping::forward), bc = render(checker, Mapping::backward);
  const InteriorAgreement ac = interior_agreement(fc, bc);
  MESSAGE(fmt::format("a wrapped checker: {:.2f} samples a covered pixel, inside {:.2f} dB",
                      samples_per_covered_pixel(fc), ac.psnr));
  CHECK(samples_per_covered_pixel(fc) <= 45);
  CHECK(ac.psnr >= 30);
}

TEST_CASE("a texel of a sliver UV triangle spans hundreds of pixels, and its splat stays near its face") {
  // A long tube with spherical UVs: its faces' UV triangles are slivers.
  const Scene s = parse_scene_text(R"({
    "camera": {"eye": [2.5, 1.2, 3.0], "target": [0, 0, 0], "fov_y_deg": 40, "width": 320, "height": 240},
    "shading": {"model": "none"},
    "objects": [{"mesh": {"shape": "cylinder", "radius": 0.25, "height": 3, "segments": [48, 1]},
                 "transform": {"rotate_deg": [0, 0, 90]}, "uv": {"source": "spherical"},
                 "texture": {"procedural": "checker", "size": [256, 256]}, "address": "wrap"}]})",
                                   "sliver.json");
  const SceneRender f = render(s, Mapping::forward), b = render(s, Mapping::backward);
  const Spill out = spill(f, b, 4);
  MESSAGE(
      fmt::format("sliver UVs: {} splats cut to their face; painted past 4 px {:.3f}%, farthest {:.1f} px",
                  f.stats["splats_cut_to_face"].dump(), 100 * out.share, out.farthest));
  CHECK(f.stats["splats_cut_to_face"].get<uint64_t>() > 1000);
  // The cut's rule: three times jsinc's 3 texels of reach at a unit footprint, and a pixel.
  CHECK(out.farthest <= 3 * 3 + 1 + 2);
}

TEST_CASE(
    "a magnified surfel is sampled finer: its cloud's silhouette is its discs' and a few cells, not its "
    "kernel's") {
  // A 24 x 24 lattice of surfels over [-1, 1]^2, seen close (some 20 px apart), a checker of
  // 2 x 2 surfels; against the plane mesh it stands for.
  const std::string d = test::temp_folder("every-scale-cloud");
  {
    std::ofstream ply(d + "/lattice.ply");
    ply << "ply\nformat ascii 1.0\nelement vertex 576\nproperty float x\nproperty float y\nproperty float z\n"
           "property float nx\nproperty float ny\nproperty float nz\nproperty uchar red\nproperty uchar "
           "green\n"
           "property uchar blue\nend_header\n";
    for (int j = 0; j < 24; ++j)
      for (int i = 0; i < 24; ++i) {
        const int c = (i / 2 + j / 2) % 2 ? 255 : 30;
        ply << fmt::format("{} 0 {} 0 1 0 {} {} {}\n", (i + 0.5) / 12 - 1, (j + 0.5) / 12 - 1, c, c, c);
      }
  }
  const char* camera =
      R"("camera": {"eye": [0, 1.2, 1.6], "target": [0, 0, 0], "fov_y_deg": 45, "width": 480, "height": 360},
    "shading": {"model": "none"})";
  const Scene cloud = parse_scene_text(
      fmt::format(R"({{{}, "objects": [{{"points": {{"file": "{}/lattice.ply"}}}}]}})", camera, d),
      d + "/cloud.json");
  const Scene plane = parse_scene_text(
      fmt::format(
          R"({{{}, "objects": [{{"mesh": {{"shape": "plane", "size": [2, 2]}}, "texture": {{"procedural": "constant"}}}}]}})",
          camera),
      d + "/plane.json");
  const SceneRender f = render(cloud, Mapping::forward, 1), mesh = render(plane, Mapping::backward);
  const Spill out = spill(f, mesh, 4);
  const auto& below = f.stats["objects"][0]["samples_below_level0"];
  MESSAGE(fmt::format(
      "magnified cloud: {} samples ({} below level 0 by level), painted past 4 px {:.3f}%, farthest "
      "{:.1f} px",
      f.stats["samples"].dump(), below.dump(), 100 * out.share, out.farthest));
  CHECK(below.size() >= 4);
  // One surfel a splat: 13.1% of the image painted past 4 px, farthest 76 px (jsinc's 3 units of
  // 20 px); now the discs' 0.75 units and 3 cells of up to 2.7 px.
  CHECK(out.share < 0.02);
  CHECK(out.farthest < 16);
  const SceneRender two = render(cloud, Mapping::forward, 2);
  CHECK(test::max_abs_diff(f.color, two.color) == 0.0);
}
