/// The supersampled reference (docs/design.md section 7): known answers, convergence, coverage,
/// determinism, and the undersampling report.

#include <doctest/doctest.h>

#include <cmath>

#include "core/measure/metrics.hpp"
#include "mesh/camera/camera.hpp"
#include "splat/reference/reference.hpp"
#include "splat/scene/scene.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

namespace {

Scene scene_from(const std::string& json) {
  return parse_scene(nlohmann::json::parse(json), "test.json");
}

const char* kSphere = R"({
  "camera": {"eye": [0, 0.3, 2.6], "target": [0, 0, 0], "fov_y_deg": 40, "width": 48, "height": 48},
  "background": [0.1, 0.2, 0.3],
  "shading": {"model": "lambert", "light_dir": [0.3, 0.8, 0.5], "ambient": 0.25},
  "objects": [{"mesh": {"shape": "sphere", "radius": 0.8},
               "texture": {"procedural": "grating", "size": [256, 128], "frequency": 0.12, "angle": 30},
               "address": "wrap"}]
})";

ReferenceRender reference(const Scene& s, int spp, int threads = 2) {
  ReferenceOptions o;
  o.spp = spp;
  o.threads = threads;
  o.quiet = true;
  return render_reference(s, o);
}

}  // namespace

TEST_CASE("a shifted camera sees at pixel x what the original sees at x + offset") {
  CameraSpec spec;
  spec.width = 64, spec.height = 48;
  const Camera c(spec, "test");
  const Camera s = c.shifted(Vec2(0.25, -0.375));
  const Vec3 p = c.to_camera(Vec3(0.3, -0.2, 0.1));
  const Vec3 a = c.homogeneous(p), b = s.homogeneous(p);
  CHECK(b.x() / b.z() == doctest::Approx(a.x() / a.z() - 0.25).epsilon(1e-12));
  CHECK(b.y() / b.z() == doctest::Approx(a.y() / a.z() + 0.375).epsilon(1e-12));
}

TEST_CASE("the reference of a constant, unshaded plane filling the view is the constant") {
  const Scene s = scene_from(R"({
    "camera": {"eye": [0, 1.2, 0.8], "target": [0, 0, 0], "fov_y_deg": 40, "width": 32, "height": 24},
    "shading": {"model": "none"},
    "objects": [{"mesh": {"shape": "plane", "size": [8, 8]},
                 "texture": {"procedural": "constant", "color": [0.3, 0.6, 0.9], "size": [16, 16]},
                 "address": "clamp"}]
  })");
  const ReferenceRender r = reference(s, 4);
  double worst = 0;
  for (size_t i = 0; i < r.color.pixel_count(); ++i) {
    const Rgba& c = r.color.data()[i];
    worst =
        std::max({worst, std::abs(c.r - 0.3), std::abs(c.g - 0.6), std::abs(c.b - 0.9), std::abs(c.a - 1.0)});
  }
  CHECK(worst < 1e-5);
  CHECK(r.description == "spp=4 pixel=gaussian(sigma=0.5) recon=catmull-rom");
}

TEST_CASE("the reference converges: N = 8 vs 16 is closer than 4 vs 8") {
  const Scene s = scene_from(kSphere);
  const ReferenceRender r4 = reference(s, 4), r8 = reference(s, 8), r16 = reference(s, 16);
  const double d48 = mse(r4.color, r8.color), d816 = mse(r8.color, r16.color);
  CAPTURE(d48);
  CAPTURE(d816);
  CHECK(d816 < 0.5 * d48);
  CHECK(d816 > 0);  // the passes really differ
}

TEST_CASE(
    "the reference anti-aliases the silhouette: partial coverage in alpha, blended with the background") {
  const Scene s = scene_from(kSphere);
  const ReferenceRender r = reference(s, 8);
  int partial = 0, background = 0;
  for (size_t i = 0; i < r.color.pixel_count(); ++i) {
    const Rgba& c = r.color.data()[i];
    if (c.a > 0.05f && c.a < 0.95f) ++partial;
    if (c.a == 0.0f) {
      ++background;
      REQUIRE(c.r == doctest::Approx(0.1).epsilon(1e-6));
      REQUIRE(c.b == doctest::Approx(0.3).epsilon(1e-6));
    }
  }
  CHECK(partial > 60);  // a ring around a disc of radius ~14 px
  CHECK(background > 500);
}

TEST_CASE("the reference is identical for 1 and 2 threads") {
  const Scene s = scene_from(kSphere);
  const ReferenceRender a = reference(s, 4, 1), b = reference(s, 4, 2);
  CHECK(mse(a.color, b.color) == 0.0);
}

TEST_CASE("pixels holding more texels than N along an axis are mapped and counted") {
  auto with_size = [](const std::string& size) {
    std::string json = kSphere;
    json.replace(json.find("[256, 128]"), 10, size);
    return scene_from(json);
  };
  // ~50 texels per pixel on a 48 x 48 view, then ~1
  const ReferenceRender coarse = reference(with_size("[4096, 2048]"), 2);
  CHECK(coarse.undersampled_pixels > 1000);
  const ReferenceRender fine = reference(with_size("[64, 32]"), 8);
  CHECK(fine.undersampled_pixels == 0);
}

TEST_SUITE_END();
