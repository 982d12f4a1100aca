// Gaussian splat scenes (splat/gaussians/): the flat-Gaussian bunny against the mesh it was made
// from, the scene keys and their refusals. The image formation itself is checked against an
// implementation in numpy (tests/python, GaussianImages).

#include <doctest/doctest.h>

#include <cmath>
#include <fstream>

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

TEST_CASE(
    "Mip-Splatting's 3D filter: the mip filter grows each Gaussian by its filter_3D, keeping its mass") {
  // Three Gaussians in an ASCII 3DGS PLY with filter_3D, and the same Gaussians with the filter
  // applied by hand (Mip-Splatting's get_scaling_with_3D_filter and get_opacity_with_3D_filter):
  // scales sqrt(s^2 + f^2), opacity o sqrt(prod s^2 / prod (s^2 + f^2)).
  const std::string d = test::temp_folder("mip-3d");
  struct G {
    double x, y, s0, s1, s2, o, f;
  };
  const std::vector<G> gs = {{-0.3, 0.1, 0.02, 0.05, 0.01, 0.9, 0.03},
                             {0.2, -0.1, 0.08, 0.02, 0.04, 0.6, 0.01},
                             {0.0, 0.25, 0.01, 0.01, 0.01, 0.99, 0.05}};
  auto ply = [&](bool with_filter, bool applied) {
    std::string t = "ply\nformat ascii 1.0\nelement vertex 3\n";
    for (const char* n : {"x", "y", "z", "f_dc_0", "f_dc_1", "f_dc_2", "opacity", "scale_0", "scale_1",
                          "scale_2", "rot_0", "rot_1", "rot_2", "rot_3"})
      t += fmt::format("property float {}\n", n);
    if (with_filter) t += "property float filter_3D\n";
    t += "end_header\n";
    for (const G& g : gs) {
      double s[3] = {g.s0, g.s1, g.s2}, o = g.o;
      if (applied) {
        double before = 1, after = 1;
        for (double& v : s) before *= v * v, v = std::sqrt(v * v + g.f * g.f), after *= v * v;
        o *= std::sqrt(before / after);
      }
      t += fmt::format("{} {} 0 1.2 0.4 -0.3 {} {} {} {} 0.9 0.1 0.2 0.3", g.x, g.y, std::log(o / (1 - o)),
                       std::log(s[0]), std::log(s[1]), std::log(s[2]));
      t += with_filter ? fmt::format(" {}\n", g.f) : "\n";
    }
    return t;
  };
  std::ofstream(d + "/filtered.ply") << ply(true, false);
  std::ofstream(d + "/applied.ply") << ply(false, true);
  auto render = [&](const std::string& file, const std::string& filter) {
    const Scene s = parse_scene_text(fmt::format(R"({{"camera": {{"eye": [0, 0, 2], "target": [0, 0, 0],
      "fov_y_deg": 40, "width": 96, "height": 96}}, "render": {{"gaussian_filter": "{}"}},
      "objects": [{{"gaussians": {{"file": "{}"}}}}]}})",
                                                 filter, file),
                                     d + "/s.json");
    SceneRenderOptions o;
    o.quiet = true;
    return render_scene(s, o).color;
  };
  const Image mip = render("filtered.ply", "mip"), by_hand = render("applied.ply", "mip");
  CHECK(test::max_abs_diff(mip, by_hand) < 1e-5);
  // Another filter leaves filter_3D alone: the file renders as the one without it.
  std::ofstream(d + "/plain.ply") << ply(false, false);
  CHECK(test::max_abs_diff(render("filtered.ply", "dilate"), render("plain.ply", "dilate")) == 0.0);
  CHECK(test::max_abs_diff(mip, render("plain.ply", "mip")) > 1e-3);  // the filter shows
  // A negative filter is refused by name.
  std::string bad = ply(true, false);
  bad.replace(bad.rfind(" 0.05\n"), 6, " -0.05\n");
  std::ofstream(d + "/bad.ply") << bad;
  try {
    render("bad.ply", "mip");
    FAIL("a negative filter_3D was read");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("filter_3D is -0.05") != std::string::npos);
  }
}

TEST_SUITE_END();

}  // namespace splat
