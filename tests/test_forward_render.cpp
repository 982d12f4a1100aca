/// Forward mapping of scenes: sample counts, agreement with backward mapping in the interior,
/// the weight sum, silhouettes under normalize and alpha, constants, thread independence.

#include <doctest/doctest.h>

#include <fmt/format.h>
#include <fstream>

#include "helpers.hpp"
#include "metrics.hpp"
#include "scene.hpp"
#include "scene_render.hpp"

using namespace splat;

namespace {

Scene scene_from(const std::string& json) {
  return parse_scene(nlohmann::json::parse(json), "test.json");
}

const char* kPlane = R"({
  "camera": {"eye": [0.1, 1.6, 1.6], "target": [0, 0, -0.2], "fov_y_deg": 45, "width": 160, "height": 120},
  "shading": {"model": "none"},
  "objects": [{"mesh": {"shape": "plane", "size": [4, 4]},
               "texture": {"procedural": "zoneplate", "size": [256, 256]}, "address": "clamp"}]
})";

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
  return forward ? render_scene_forward(s, o) : render_scene_backward(s, o);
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

TEST_CASE("a plane of two triangles with UVs over an N x N texture makes exactly N^2 samples") {
  Scene s = scene_from(kPlane);
  for (int n : {64, 100}) {
    s.objects[0].texture.procedural.values["size"] = Json::array({n, n});
    const SceneRender r = render(s, "jsinc", true);
    CHECK(r.stats["samples"] == n * n);
    CHECK(r.stats["objects"][0]["culled"]["back_facing"] == 0);
  }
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
    }
  }
}

TEST_CASE("at a silhouette normalize paints the spill at full strength, alpha gives it partial coverage") {
  Scene s = scene_from(kTorus);
  s.shading.model = "none";
  const SceneRender b = render(s, "jsinc", false);
  const SceneRender normalized = render(s, "jsinc", true);
  s.render.normalization = "alpha";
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

TEST_CASE("splat render --mapping forward is byte-identical for 1 and 2 threads") {
  const std::string d = test::temp_folder("fwd-threads");
  const std::string scene = std::string(SPLAT_SOURCE_DIR) + "/scenes/occlusion.json";
  const std::string common = "render " + scene +
                             " --mapping forward --set camera.width=96 --set camera.height=96 "
                             "--quiet --aov weight,count";
  REQUIRE(test::run_tool(common + " --threads 1 -o " + d + "/a.exr").exit_code == 0);
  REQUIRE(test::run_tool(common + " --threads 2 -o " + d + "/b.exr").exit_code == 0);
  std::ifstream a(d + "/a.exr", std::ios::binary), b(d + "/b.exr", std::ios::binary);
  const std::string sa((std::istreambuf_iterator<char>(a)), {}), sb((std::istreambuf_iterator<char>(b)), {});
  CHECK(sa.size() > 1000);
  CHECK(sa == sb);
}
