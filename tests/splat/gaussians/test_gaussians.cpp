// Gaussian splat scenes (splat/gaussians/): the flat-Gaussian bunny against the mesh it was made
// from, the scene keys and their refusals. The image formation itself is checked against an
// implementation in numpy (tests/python, GaussianImages).

#include <doctest/doctest.h>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "core/measure/comparison.hpp"
#include "helpers.hpp"
#include "splat/render/render_scene.hpp"
#include "splat/scene/scene_boundary.hpp"
#include "splat/studies/study.hpp"

namespace splat {

namespace {

const std::string kScenes = std::string(SPLAT_SOURCE_DIR) + "/scenes/";

std::string refusal(const std::string& scene_text) {
  try {
    render_scene(parse_scene_text(scene_text, kScenes + "t.json"), {});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_SUITE_BEGIN("unit");

TEST_CASE("the flat-Gaussian bunny scores 30 dB inside against the mesh it was made from") {
  // scenes/bunny-gaussians.ply is `splat points --gaussians scenes/bunny-gaussians-mesh.json`:
  // one flat Gaussian a surfel, unshaded as the mesh scene is.
  const Scene mesh = load_scene(kScenes + "bunny-gaussians-mesh.json");
  const Scene gaussians = load_scene(kScenes + "bunny-gaussians.json");
  CHECK(gaussians.has_gaussians());
  SceneRenderOptions o;
  o.threads = 2;
  const SceneRender truth = render_scene(mesh, o), g = render_scene(gaussians, o);
  // The Gaussians' values are display values; the mesh's are linear: compared as a PNG holds both.
  const std::vector<float> distance = scene_boundary_distance(mesh, 512, 512, "mesh");
  const Comparison c = compare_images(g.color, display_values(truth.color), distance, 4, Luma::rec709);
  MESSAGE("inside: " << c.interior.psnr << " dB, SSIM " << c.interior.ssim << "; band " << c.boundary.psnr);
  CHECK(c.interior.psnr >= 30);
  CHECK(c.interior.ssim >= 0.97);
  CHECK(g.stats["gaussians"]["drawn"].get<size_t>() > 30000);
}

TEST_CASE("Gaussian scenes: their keys, and refusals in one line") {
  const std::string camera = R"("camera": {"width": 32, "height": 24})";
  const std::string g = R"({"gaussians": {"file": "bunny-gaussians.ply"}})";
  CHECK(
      refusal(
          fmt::format(
              R"({{{}, "objects": [{}, {{"mesh": {{"shape": "sphere"}}, "texture": {{"procedural": "checker"}}}}]}})",
              camera, g))
          .find("holds Gaussian objects alone") != std::string::npos);
  CHECK(
      refusal(
          fmt::format(
              R"({{{}, "objects": [{{"gaussians": {{"file": "x.ply"}}, "texture": {{"procedural": "checker"}}}}]}})",
              camera))
          .find("a gaussians object has no texture") != std::string::npos);
  CHECK(refusal(fmt::format(R"({{{}, "objects": [{{"gaussians": {{}}}}]}})", camera))
            .find("required: the Gaussians' file") != std::string::npos);
  try {
    render_scene(parse_scene_text(
                     fmt::format(R"({{{}, "render": {{"gaussian_filter": "compensatd"}}, "objects": [{}]}})",
                                 camera, g),
                     kScenes + "t.json"),
                 {});
    FAIL("a misspelt filter rendered");
  } catch (const UsageError& e) {
    CHECK(std::string(e.what()).find("did you mean 'compensated'") != std::string::npos);
    CHECK(std::string(e.what()).rfind(kScenes + "t.json:/render/gaussian_filter: ", 0) == 0);
  }
  // The same bytes for any thread count, and the filter named in the stats.
  const Scene s = parse_scene_text(
      fmt::format(R"({{{}, "render": {{"gaussian_filter": "mip"}}, "objects": [{}]}})",
                  R"("camera": {"width": 96, "height": 96, "eye": [0.45, 0.5, 3.9], "target": [0, 0, 0]})",
                  g),
      kScenes + "t.json");
  SceneRenderOptions one, two;
  one.threads = 1, two.threads = 2;
  const SceneRender a = render_scene(s, one), b = render_scene(s, two);
  CHECK(test::max_abs_diff(a.color, b.color) == 0);
  CHECK(a.stats["filter"] == "mip:variance=0.1");
}

TEST_SUITE_END();

}  // namespace splat
