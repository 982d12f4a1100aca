/// Forward mapping of scenes: sample counts, agreement with backward mapping in the interior,
/// the weight sum, silhouettes under normalize and alpha, constants, thread independence.

#include <doctest/doctest.h>

#include <fmt/format.h>
#include <array>
#include <bit>
#include <cstring>
#include <fstream>

#include "core/measure/metrics.hpp"
#include "helpers.hpp"
#include "splat/forward/surface_samples.hpp"
#include "splat/render/interior_agreement.hpp"
#include "splat/render/render_scene.hpp"
#include "splat/scene/scene.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

namespace {

Scene scene_from(const std::string& json) {
  return parse_scene(nlohmann::json::parse(json), "test.json");
}

const char* kPlane = test::kSlantedPlane;

const char* kTorus = R"({
  "camera": {"eye": [0, 2.0, 2.4], "target": [0, 0, 0], "fov_y_deg": 40, "width": 160, "height": 160},
  "shading": {"model": "lambert"},
  "objects": [{"mesh": {"shape": "torus", "segments": [96, 32]}, "uv": {"scale": [4, 1]},
               "texture": {"procedural": "checker", "checks": 8, "size": [256, 256]}}]
})";

SceneRender render(const Scene& s, const std::string& filter, bool forward) {
  SceneRenderOptions o;
  o.filter_spec = filter;
  o.quiet = true;
  return render_scene(s, forward ? Mapping::forward : Mapping::backward, o);
}

// Interior: every pixel within `d` is covered and within 10% of this pixel's depth.
std::vector<bool> interior_mask(const SceneRender& r, int d) {
  const int w = r.color.width(), h = r.color.height();
  std::vector<bool> m(static_cast<size_t>(w) * h, false);
  for (int y = d; y < h - d; ++y)
    for (int x = d; x < w - d; ++x) {
      const float z = r.depth[static_cast<size_t>(y) * w + x];
      bool ok = std::isfinite(z);
      for (int dy = -d; ok && dy <= d; ++dy)
        for (int dx = -d; ok && dx <= d; ++dx) {
          const float n = r.depth[static_cast<size_t>(y + dy) * w + x + dx];
          ok = std::isfinite(n) && std::abs(n - z) <= 0.1f * z;
        }
      m[static_cast<size_t>(y) * w + x] = ok;
    }
  return m;
}

}  // namespace

TEST_CASE("a plane of two triangles with UVs over an N x N texture makes exactly N^2 samples at level 0") {
  // One sample a texel: the texel lattice's rasterization (the level of detail would sample the
  // magnified texels of the near rows finer, and skip those off screen).
  Scene s = scene_from(kPlane);
  s.render.forward_levels = ForwardLevels::level0;
  for (int n : {64, 100}) {
    s.objects[0].texture.procedural.values["size"] = Json::array({n, n});
    const SceneRender r = render(s, "jsinc", true);
    CHECK(r.stats["samples"] == n * n);
    CHECK(r.stats["objects"][0]["culled"]["back_facing"] == 0);
  }
}

TEST_CASE("the sample budget is 64 samples a rendered pixel, at least 48M") {
  CHECK(sample_budget(512 * 512) == 48'000'000);
  CHECK(sample_budget(1024 * 1024) == 67'108'864);
  CHECK(sample_budget(uint64_t{8192} * 8192) == uint64_t{64} * 8192 * 8192);  // bunny-text makes 292M
  CHECK(sample_budget(512 * 512) == sample_budget(0));                        // a window's, as small as it is
}

TEST_CASE("a cube's faces turned away are counted as their samples would be, and not sampled") {
  // Each face of the cube is its own UV square, scaled to [0, 2] x [0, 1] over 64 x 64 texels with
  // border addressing: 2 x 64^2 texel centers a face, half of them outside the texture, each
  // less than a pixel across (none magnified). From this eye the faces +x, +y, +z face it and
  // -x, -y, -z are turned away.
  Scene s = scene_from(R"({
    "camera": {"eye": [3, 2.5, 4], "target": [0, 0, 0], "fov_y_deg": 40, "width": 160, "height": 120},
    "shading": {"model": "none"},
    "objects": [{"mesh": {"shape": "cube"}, "uv": {"scale": [2, 1]},
                 "texture": {"procedural": "checker", "size": [64, 64]}, "address": "border"}]
  })");
  constexpr int kFace = 64 * 64;  // inside the texture, per face
  s.render.forward_levels = ForwardLevels::level0;
  const SceneRender level0 = render(s, "jsinc", true);
  const auto& o = level0.stats["objects"][0];
  CHECK(o["samples"] == 12 * kFace);
  CHECK(o["culled"]["outside_texture"] == 6 * kFace);  // every face's half past u = 1
  CHECK(o["culled"]["back_facing"] == 3 * kFace);      // the rest of the three turned away
  CHECK(o["pyramid_skipped"]["back_facing_faces"] == 0);
  CHECK(level0.stats["splats"] == 3 * kFace);
  // The pyramid's quadtree skips the turned-away faces (two triangles each) whole.
  s.render.forward_levels = ForwardLevels::pyramid;
  const SceneRender pyramid = render(s, "jsinc", true);
  const auto& p = pyramid.stats["objects"][0];
  CHECK(p["pyramid_skipped"]["back_facing_faces"] == 6);
  CHECK(p["culled"]["back_facing"] == 0);
  CHECK(p["samples"] == 6 * kFace);
  CHECK(pyramid.stats["splats"] == 3 * kFace);
  // Every sample here is at level 0 either way, so the images agree to the rounding of sums
  // taken in another order (the quadtree's, not the rows').
  CHECK(p["samples_by_level"][0] == 6 * kFace);
  CHECK(test::max_abs_diff(level0.color, pyramid.color) < 1e-5);
}

TEST_CASE("forward and backward agree in the interior, where the weight sum is about 1") {
  for (const char* json : {kPlane, kTorus}) {
    const Scene s = scene_from(json);
    for (const std::string filter : {"jsinc", "ewa"}) {
      CAPTURE(filter);
      const SceneRender f = render(s, filter, true), b = render(s, filter, false);
      const std::vector<bool> inside = interior_mask(b, 8);
      double se = 0;
      size_t n = 0, near_one = 0;
      for (size_t i = 0; i < inside.size(); ++i) {
        if (!inside[i]) continue;
        for (int c = 0; c < 3; ++c) {
          const double d = double(f.color.data()[i][c]) - b.color.data()[i][c];
          se += d * d;
        }
        ++n;
        near_one += std::abs(f.weight[i] - 1.0f) <= 0.05f;
      }
      REQUIRE(n > 2000);
      const double p = psnr_from_mse(se / (3.0 * n)), share = double(near_one) / n;
      MESSAGE(fmt::format(
          "{} {}: forward vs backward interior PSNR {:.1f} dB over {} px; weight within 0.05 of 1: "
          "{:.2f}%",
          json == kPlane ? "plane" : "torus", filter, p, n, 100 * share));
      CHECK(p >= 35.0);
      CHECK(share >= 0.99);
      // The render's own count of it (a 4 px band from coverage and depth edges): more pixels
      // than this 8 px interior, nearly the same verdict (EWA's Gaussian reaches past 4 px at the
      // plane's border: 98.7% there).
      const auto& iw = f.stats["interior_weight"];
      CHECK(iw["pixels"].get<uint64_t>() > n);
      CHECK(iw["pixels"].get<uint64_t>() < inside.size());
      CHECK(iw["within_0.05"].get<double>() >= 0.985);
    }
  }
}

TEST_CASE("at a silhouette normalize paints the spill at full strength, alpha gives it partial coverage") {
  Scene s = scene_from(kTorus);
  s.shading.model = "none";
  const SceneRender b = render(s, "jsinc", false);
  const SceneRender normalized = render(s, "jsinc", true);
  s.render.normalization = Normalization::alpha;
  const SceneRender alpha = render(s, "jsinc", true);
  size_t spill = 0;
  double normalized_alpha = 0, alpha_alpha = 0;
  for (size_t i = 0; i < b.color.pixel_count(); ++i) {
    if (b.color.data()[i].a > 0 || normalized.count[i] == 0 || std::abs(normalized.weight[i]) < 1e-3f)
      continue;
    ++spill;  // outside the backward coverage, reached by splats
    normalized_alpha += normalized.color.data()[i].a;
    alpha_alpha += alpha.color.data()[i].a;
  }
  MESSAGE(fmt::format("{} spill pixels: mean alpha {:.3f} under normalize, {:.3f} under alpha", spill,
                      normalized_alpha / spill, alpha_alpha / spill));
  CHECK(spill > 100);
  CHECK(normalized_alpha / spill == doctest::Approx(1.0));
  CHECK(alpha_alpha / spill < 0.6);
}

TEST_CASE("forward: a constant texture gives the constant on every pixel with weight") {
  Scene s = scene_from(kTorus);
  s.shading.model = "none";
  s.objects[0].texture.procedural = Spec::parse("constant:color=[0.3,0.6,0.2],size=[128,64]", "test");
  const SceneRender r = render(s, "jsinc", true);
  size_t weighted = 0;
  for (size_t i = 0; i < r.color.pixel_count(); ++i) {
    if (r.count[i] == 0 || std::abs(r.weight[i]) < 1e-3f) continue;
    ++weighted;
    REQUIRE(r.color.data()[i].g == doctest::Approx(0.6).epsilon(1e-3));
  }
  CHECK(weighted > 5000);
}

TEST_CASE(
    "a ground plane across the near plane beside the camera: its squares behind and off screen culled by "
    "block") {
  // 200 x 200 units of one colour under an eye 0.3 above it: the plane runs on behind the camera
  // and far past the frame's sides, where square-by-square the walk visited 171M squares.
  Scene s = scene_from(R"({
    "camera": {"eye": [0, 0.3, 0], "target": [0, 0, -3], "fov_y_deg": 60, "width": 160, "height": 120, "near": 0.1},
    "shading": {"model": "none"},
    "objects": [{"mesh": {"shape": "plane", "size": [200, 200]},
                 "texture": {"procedural": "constant", "color": [0.8, 0.5, 0.2]}}]
  })");
  const SceneRender r = render(s, "jsinc", true);
  const auto& skipped = r.stats["objects"][0]["pyramid_skipped"];
  CHECK(skipped["behind_near_plane"].get<double>() + skipped["off_screen"].get<double>() < 2e7);
  // Every pixel below the horizon has the constant; the sky none.
  size_t ground = 0;
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x) {
      const size_t i = static_cast<size_t>(y) * 160 + x;
      if (!std::isfinite(r.depth[i])) continue;
      ++ground;
      REQUIRE(r.color.data()[i].g == doctest::Approx(0.5).epsilon(1e-3));
    }
  CHECK(ground > 160 * 55);
}

TEST_CASE("splats centered off screen still reach the frame's edge: the weight there is the interior's") {
  // The plane runs past the frame on three sides. A splat whose support reaches into the frame
  // must not be taken for out of view: if it were, the edge pixels would lose up to half their
  // weight. The splats wholly outside are counted.
  const SceneRender r = render(scene_from(kPlane), "jsinc:radius=2", true);
  const int w = r.color.width(), h = r.color.height();
  // (The plane's near corner asks for a magnified level, so it is walked, and its squares off
  // screen are skipped before sampling: 4,832 splats reach the splatter out of view.)
  CHECK(r.stats["splats_out_of_view"].get<uint64_t>() > 2000);
  size_t edge = 0, near_one = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (x != 0 && x != w - 1 && y != h - 1) continue;  // the left, right and bottom edges
      const size_t i = static_cast<size_t>(y) * w + x;
      if (!std::isfinite(r.depth[i])) continue;
      ++edge, near_one += std::abs(r.weight[i] - 1) <= 0.05f;
    }
  INFO(fmt::format("{} of {} edge pixels within 0.05 of weight 1", near_one, edge));
  CHECK(edge > 300);
  CHECK(near_one >= 0.95 * edge);
}

namespace {

// Distance in pixels (Chebyshev, capped at `cap`) from each pixel to the nearest edge of the
// backward render: a change of coverage, or of depth by more than 5%.
std::vector<int> distance_to_edges(const SceneRender& b, int cap) {
  const int w = b.color.width(), h = b.color.height();
  auto at = [&](int x, int y) { return b.depth[static_cast<size_t>(y) * w + x]; };
  std::vector<bool> edge(static_cast<size_t>(w) * h, false);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (auto [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}}) {
        if (x + dx >= w || y + dy >= h) continue;
        const float a = at(x, y), c = at(x + dx, y + dy);
        if (std::isfinite(a) != std::isfinite(c) || (std::isfinite(a) && std::abs(a - c) > 0.05f * a))
          edge[static_cast<size_t>(y) * w + x] = edge[static_cast<size_t>(y + dy) * w + x + dx] = true;
      }
  std::vector<int> d(edge.size(), cap);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int r = 0; r < cap && d[static_cast<size_t>(y) * w + x] == cap; ++r)
        for (int yy = std::max(0, y - r); yy <= std::min(h - 1, y + r); ++yy)
          for (int xx = std::max(0, x - r); xx <= std::min(w - 1, x + r); ++xx)
            if (edge[static_cast<size_t>(yy) * w + xx]) d[static_cast<size_t>(y) * w + x] = r;
  return d;
}

}  // namespace

TEST_CASE("leakage lies along silhouettes, occlusion edges and borders, nowhere else") {
  // occlusion: a sphere over a plane (silhouette over a surface, the plane's far border);
  // border: an open cylinder under border addressing (rims, the chart's own seam).
  for (const char* name : {"occlusion", "border"}) {
    CAPTURE(name);
    std::vector<std::string> sets = {"camera.width=160", "camera.height=160"};
    const Scene s = load_scene(std::string(SPLAT_SOURCE_DIR) + "/scenes/" + name + ".json", sets);
    const SceneRender f = render(s, "jsinc", true), b = render(s, "jsinc", false);
    const std::vector<int> d = distance_to_edges(b, 12);
    size_t leaking = 0, far = 0, covered_far = 0;
    int farthest = 0;
    for (size_t i = 0; i < d.size(); ++i) {
      const bool leaks = f.count[i] > 0 && std::abs(1 - f.weight[i]) > 0.05f;
      if (!leaks) {
        covered_far += d[i] >= 12 && f.count[i] > 0;
        continue;
      }
      ++leaking;
      farthest = std::max(farthest, d[i]);
      far += d[i] > 6;
    }
    MESSAGE(
        fmt::format("{}: {} pixels leak by more than 0.05; {} of them farther than 6 px from an edge "
                    "(farthest {} px); {} pixels >= 12 px inside do not leak",
                    name, leaking, far, farthest, covered_far));
    CHECK(leaking > 50);                           // the edges do leak
    CHECK(double(far) <= 0.01 * double(leaking));  // and only the edges
  }
}

TEST_CASE("a forward render keeps only the planes asked for, with the same color and weight bytes") {
  // The torus is shaded (its normals are kept either way); under `none` shading the normals go too.
  for (const char* shading : {"lambert", "none"}) {
    Scene s = scene_from(kTorus);
    s.shading.model = shading;
    SceneRenderOptions all, bare;
    all.quiet = bare.quiet = true;
    bare.planes = {false, false, false};
    const SceneRender a = render_scene(s, Mapping::forward, all), b = render_scene(s, Mapping::forward, bare);
    INFO("shading " << shading);
    REQUIRE(a.color.pixel_count() == b.color.pixel_count());
    size_t differ = 0, landed = 0, landed_uncounted = 0;
    for (size_t i = 0; i < a.weight.size(); ++i) {
      const Rgba &p = a.color.data()[i], &q = b.color.data()[i];
      differ += std::memcmp(&p, &q, sizeof p) != 0 ||
                std::bit_cast<uint32_t>(a.weight[i]) != std::bit_cast<uint32_t>(b.weight[i]);
      landed += b.landed[i];
      landed_uncounted += (b.landed[i] != 0) != (a.count[i] > 0);
    }
    CHECK(differ == 0);
    CHECK(landed_uncounted == 0);  // landed is count > 0
    CHECK(landed > a.weight.size() / 4);
    CHECK(b.count.empty());
    CHECK(b.depth.empty());
    CHECK(b.normal.empty() == (std::string(shading) == "none"));
    CHECK(a.normal.size() == a.weight.size());
  }
}

TEST_CASE("forward depth is the splats' weighted depth and agrees with the depth pass inside") {
  const Scene s = scene_from(kTorus);
  const SceneRender f = render(s, "jsinc", true), b = render(s, "jsinc", false);
  const std::vector<bool> inside = interior_mask(b, 4);
  double worst = 0;
  size_t n = 0;
  for (size_t i = 0; i < inside.size(); ++i) {
    if (!inside[i]) continue;
    ++n;
    worst = std::max(worst, std::abs(double(f.depth[i]) - b.depth[i]) / b.depth[i]);
  }
  MESSAGE(fmt::format("forward depth within {:.2e} (relative) of the depth pass on {} interior pixels", worst,
                      n));
  REQUIRE(n > 2000);
  CHECK(worst < 2e-3);
}

TEST_CASE("a plane to the horizon samples from the pyramid: bounded samples, no spill into the sky") {
  // 200 x 200 with the checker repeated 50 times: one sample per texel would be 655M.
  Scene s = load_scene(std::string(SPLAT_SOURCE_DIR) + "/scenes/plane-checker.json",
                       {"camera.width=160", "camera.height=120", "objects.0.texture.size=[128,128]",
                        "render.forward_levels=\"pyramid\""});
  const SceneRender f = render(s, "jsinc", true), b = render(s, "jsinc", false);
  CHECK(f.stats["forward_pyramid_used"] == true);
  const uint64_t samples = f.stats["samples"];
  const auto levels = f.stats["objects"][0]["samples_by_level"];
  MESSAGE(fmt::format("{} samples over levels {}", samples, levels.dump()));
  CHECK(samples < 2'000'000);
  CHECK(levels.at(3).get<uint64_t>() > 0);
  // Beside the camera a texel's support reaches behind it; cut at the near plane, its splat is
  // evaluated only where the plane is in front (uncut: 4,387 evaluations a splat in view, nearly
  // all of weight 0, as such splats' boxes were the whole view; cut: 54).
  const double in_view = f.stats["splats"].get<double>() - f.stats["splats_out_of_view"].get<double>();
  MESSAGE(fmt::format("{:.1f} kernel evaluations per splat in view",
                      f.stats["kernel_evaluations"].get<double>() / in_view));
  CHECK(f.stats["kernel_evaluations"].get<double>() < 100 * in_view);
  // The sky (no backward coverage, more than 4 px above the horizon) keeps the background.
  const int w = b.color.width();
  size_t sky = 0, painted = 0;
  for (size_t i = 0; i < b.color.pixel_count(); ++i) {
    const int y = static_cast<int>(i / w), x = static_cast<int>(i % w);
    bool clear = y + 4 < b.color.height();
    for (int dy = 0; clear && dy <= 4; ++dy) clear = !std::isfinite(b.depth[(y + dy) * w + x]);
    if (!clear) continue;
    ++sky;
    painted += f.count[i] > 0;
  }
  MESSAGE(fmt::format("{} sky pixels, {} reached by splats", sky, painted));
  CHECK(sky > 3000);
  CHECK(painted == 0);
  // Near the camera, level 0: forward and backward agree there.
  double se = 0;
  size_t n = 0;
  for (int y = 100; y < 120; ++y)
    for (int x = 20; x < 140; ++x)
      for (int c = 0; c < 3; ++c, ++n) {
        const double e = double(f.color.at(x, y)[c]) - b.color.at(x, y)[c];
        se += e * e;
      }
  const double p = psnr_from_mse(se / n);
  MESSAGE(fmt::format("near the camera: forward vs backward {:.1f} dB", p));
  CHECK(p > 30);
}

TEST_CASE("the footprint support clips jsinc across a rotated anisotropic footprint, keeping weight 1") {
  // A plane seen at a grazing angle and rotated 30 degrees in the texture: footprints minified
  // along one diagonal of texture space.
  Scene s = scene_from(kPlane);
  s.objects[0].rotate_deg = Vec3(0, 30, 0);
  s.shading.model = "none";
  const SceneRender b = render(s, "jsinc", false);
  s.render.splat_support = SplatSupport::kernel;
  const SceneRender whole = render(s, "jsinc", true);
  s.render.splat_support = SplatSupport::footprint;
  const SceneRender clipped = render(s, "jsinc", true);
  CHECK(clipped.stats["splats_clipped"].get<uint64_t>() > 1000);
  CHECK(whole.stats["splats_clipped"] == 0);
  const std::vector<bool> inside = interior_mask(b, 8);
  size_t n = 0, near_one = 0, reach_whole = 0, reach_clipped = 0;
  for (size_t i = 0; i < inside.size(); ++i) {
    reach_whole += whole.count[i] > 0, reach_clipped += clipped.count[i] > 0;
    if (!inside[i]) continue;
    ++n;
    near_one += std::abs(clipped.weight[i] - 1) <= 0.05f;
  }
  MESSAGE(
      fmt::format("clipped: weight within 0.05 of 1 on {:.2f}% of {} interior pixels; pixels reached "
                  "{} (whole kernel {})",
                  100.0 * near_one / n, n, reach_clipped, reach_whole));
  CHECK(double(near_one) / n >= 0.99);
  CHECK(reach_clipped <= reach_whole);
}

TEST_CASE("forward mapping shows the inside of an open surface: the border cylinder's far wall") {
  // Back faces are culled only on closed meshes; the open cylinder's inner wall is seen through
  // its rim and must be splatted like the outside (before, it was a hole of weight 0).
  const std::vector<std::string> sets = {"camera.width=128", "camera.height=128"};
  const Scene s = load_scene(std::string(SPLAT_SOURCE_DIR) + "/scenes/border.json", sets);
  SceneRenderOptions o;
  o.quiet = true;
  const SceneRender back = render_scene(s, Mapping::backward, o);
  const SceneRender fwd = render_scene(s, Mapping::forward, o);
  int covered = 0, holes = 0;
  for (int y = 2; y < 126; ++y)
    for (int x = 2; x < 126; ++x) {
      // well inside the backward coverage: a 5 x 5 neighbourhood all covered
      bool inside = true;
      for (int j = -2; j <= 2; ++j)
        for (int i = -2; i <= 2; ++i) inside = inside && back.color.at(x + i, y + j).a > 0;
      if (!inside) continue;
      ++covered;
      if (fwd.weight[static_cast<size_t>(y) * 128 + x] < 0.5f) ++holes;
    }
  CHECK(covered > 3000);
  CHECK(holes < covered / 100);
}

TEST_CASE("a thin open part's back does not show through its front, however its faces are wound") {
  // A flattened tube open at both ends, 0.02 thick at 3 units: its back lies within the depth
  // test's relative tolerance of its front (0.7% < 2%), and an open mesh's faces turned away are
  // not culled. A splat counts only where the depth pass sees its side of the sheet (sees_back);
  // before, the back's checker was summed into the front (weight 2, 11 dB inside). Every third
  // face wound the other way (an exporter's accident) changes nothing: the sheet is oriented.
  const std::string d = test::temp_folder("thin-tube");
  for (const bool mixed : {false, true}) {
    const std::string obj = d + (mixed ? "/mixed.obj" : "/tube.obj");
    {
      std::ofstream f(obj);
      const int n = 64;
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i <= n; ++i) {
          const double a = 2 * M_PI * i / n;
          f << fmt::format("v {} {} {}\nvt {} {}\n", 0.5 * std::cos(a), 1.6 * j - 0.8, 0.01 * std::sin(a),
                           double(i) / n, j);
        }
      for (int i = 0; i < n; ++i) {
        const int a = i + 1, b = i + 2, c = i + n + 3, e = i + n + 2;
        f << (mixed && i % 3 == 1 ? fmt::format("f {3}/{3} {2}/{2} {1}/{1} {0}/{0}\n", a, b, c, e)
                                  : fmt::format("f {0}/{0} {1}/{1} {2}/{2} {3}/{3}\n", a, b, c, e));
      }
    }
    const Scene s = scene_from(fmt::format(R"({{
      "camera": {{"eye": [0.3, 0.4, 3], "target": [0, 0, 0], "fov_y_deg": 40, "width": 256, "height": 256}},
      "shading": {{"model": "none"}},
      "objects": [{{"mesh": {{"file": "{}"}},
                   "texture": {{"procedural": "checker", "checks": 8, "size": [256, 256]}}}}]}})",
                                           obj));
    const SceneRender f = render(s, "", true), b = render(s, "", false);
    const InteriorAgreement a = interior_agreement(f, b);
    INFO("mixed winding " << mixed << ": " << a.psnr << " dB, " << a.weight_near_one);
    CHECK(a.pixels > 10000);
    CHECK(a.weight_near_one >= 0.99);  // 1.0 measured
    CHECK(a.psnr >= 50);               // 56.4 dB measured
  }
}

TEST_CASE("a closed mesh the camera is inside shows its inside, as the same mesh opened does") {
  // A closed box, wound outwards, seen from within: every face the camera sees is turned away.
  // Those the depth pass shows are sampled (SampleOptions::backs_seen); the rest are culled whole, as
  // on a closed mesh seen from outside. Before, all were culled: no weight anywhere. Opened (its
  // side behind the camera left out), nothing is culled: the image must be the same.
  const std::string d = test::temp_folder("inside-box");
  for (const bool closed : {true, false}) {
    std::ofstream f(d + (closed ? "/closed.obj" : "/open.obj"));
    for (int c = 0; c < 8; ++c)
      f << fmt::format("v {} {} {}\n", c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1);
    f << "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n";
    // Each side's corners counter-clockwise seen from outside; the third is x = -1.
    const std::array<int, 4> sides[6] = {{1, 3, 4, 2}, {5, 6, 8, 7}, {1, 5, 7, 3},
                                         {2, 4, 8, 6}, {1, 2, 6, 5}, {3, 7, 8, 4}};
    for (int i = 0; i < 6; ++i)
      if (closed || i != 2)
        f << fmt::format("f {0}/1 {1}/2 {2}/3\nf {0}/1 {2}/3 {3}/4\n", sides[i][0], sides[i][1], sides[i][2],
                         sides[i][3]);
  }
  auto box = [&](const char* name) {
    return scene_from(fmt::format(R"({{
      "camera": {{"eye": [0.2, -0.1, 0.3], "target": [1, 0.8, -1], "fov_y_deg": 60, "width": 192, "height": 128}},
      "shading": {{"model": "none"}},
      "objects": [{{"mesh": {{"file": "{}/{}.obj"}},
                   "texture": {{"procedural": "checker", "checks": 4, "size": [128, 128]}}}}]}})",
                                  d, name));
  };
  const SceneRender f = render(box("closed"), "", true), open = render(box("open"), "", true);
  CHECK(f.stats["pixels_with_weight"].get<uint64_t>() == 192u * 128u);  // 0 before
  CHECK(std::memcmp(f.color.data(), open.color.data(), 192u * 128u * sizeof(Rgba)) == 0);
  // Against backward: the edges where two walls meet differ (backward's filter wraps across the
  // texture's edge there), the walls agree.
  const InteriorAgreement a = interior_agreement(f, render(box("closed"), "", false));
  INFO(a.psnr << " dB, " << a.weight_near_one);
  CHECK(a.pixels > 20000);
  CHECK(a.weight_near_one >= 0.99);  // 0.992 measured
  CHECK(a.psnr >= 30);               // 33.8 dB measured
}

TEST_CASE("a uniform face magnified by its own perspective is sampled throughout") {
  // A constant material's face is sampled on its own chart, scaled to the screen at the mean of
  // its corners: on a floor from 0.3 to 12 units ahead its near part is magnified several times,
  // a level below 0 well inside the face. The walk took the interior's level-0 texels for
  // leaves there, as on a textured face past its edges' band, and their share was 0: holes
  // (8.9 dB inside against backward, 22% of the interior's weight within 0.05 of 1).
  const Scene s = scene_from(R"({
    "camera": {"eye": [0, 0.4, 0], "target": [0, 0, -3], "fov_y_deg": 60, "width": 160, "height": 120},
    "shading": {"model": "none"},
    "objects": [{"mesh": {"shape": "plane", "size": [6, 12]}, "transform": {"translate": [0, 0, -6.3]},
                 "texture": {"procedural": "constant", "color": [0.8, 0.5, 0.2]}}]})");
  const SceneRender f = render(s, "", true), b = render(s, "", false);
  const InteriorAgreement a = interior_agreement(f, b);
  INFO(a.psnr << " dB, " << a.weight_near_one << ", " << f.stats["pixels_with_weight"] << " of "
              << f.stats["pixels_covered"]);
  CHECK(a.pixels > 5000);
  CHECK(f.stats["pixels_with_weight"].get<uint64_t>() >= f.stats["pixels_covered"].get<uint64_t>());
  CHECK(a.weight_near_one >= 0.99);  // 0.9998 measured
  CHECK(a.psnr >= 60);               // 131 dB measured: one colour
}

TEST_SUITE_END();
