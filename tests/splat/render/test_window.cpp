// Crop windows (core/geometry/pixel_window.hpp): a window's pixels are the same bytes as those pixels of
// the whole render, in both mappings and the reference, for windows that cut through tiles,
// silhouettes and splats reaching across their edges.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "core/base/error.hpp"
#include "core/geometry/pixel_window.hpp"
#include "helpers.hpp"
#include "splat/reference/reference.hpp"
#include "splat/render/render_scene.hpp"
#include "splat/scene/scene.hpp"

using namespace splat;

namespace {

// How many values of the window's planes differ from the whole render's (every plane kept).
size_t differing(const SceneRender& whole, const SceneRender& part, const PixelWindow& w, int width) {
  size_t n = 0;
  for (int y = w.y0; y < w.y1; ++y)
    for (int x = w.x0; x < w.x1; ++x) {
      const size_t i = static_cast<size_t>(y) * width + x;
      const size_t j = static_cast<size_t>(y - w.y0) * w.width() + (x - w.x0);
      for (int c = 0; c < 4; ++c) n += whole.color.at(x, y)[c] != part.color.at(x - w.x0, y - w.y0)[c];
      n += whole.depth[i] != part.depth[j] && !(std::isinf(whole.depth[i]) && std::isinf(part.depth[j]));
      n += whole.normal[i] != part.normal[j];
      if (!whole.weight.empty()) n += whole.weight[i] != part.weight[j] || whole.count[i] != part.count[j];
    }
  return n;
}

// Windows of a 512 x 512 image: a corner, one that cuts every 64-pixel tile it meets, one pixel,
// a strip to the image's right and bottom edges.
const std::vector<PixelWindow> kWindows = {
    {0, 0, 64, 64}, {37, 11, 301, 200}, {100, 130, 101, 131}, {250, 0, 512, 512}};

}  // namespace

TEST_SUITE_BEGIN("unit");

TEST_CASE("a window's pixels are the whole render's, both mappings, meshes and a cloud") {
  const std::string scenes = std::string(SPLAT_SOURCE_DIR) + "/scenes/";
  struct Case {
    std::string scene;
    Mapping mapping;
    std::vector<std::string> sets;
    std::vector<PixelWindow> windows = kWindows;
  };
  // An image whose sides are no multiple of the splatter's 64-pixel tiles: the last tiles are cut.
  const std::vector<std::string> odd = {"camera.width=500", "camera.height=380"};
  const std::vector<PixelWindow> odd_windows = {{437, 301, 500, 380}, {0, 0, 500, 380}, {63, 64, 129, 65}};
  const std::vector<Case> cases = {
      {"bunny-text.json", Mapping::backward, {}},
      {"bunny-text.json", Mapping::forward, {}},
      {"occlusion.json", Mapping::forward, {"render.visibility=\"fuzzy\""}},
      {"border.json", Mapping::forward, {"render.normalization=\"alpha\""}},
      {"bunny-points.json", Mapping::forward, {"render.filter=\"jsinc\""}},
      {"bunny-text.json", Mapping::forward, odd, odd_windows},
      {"bunny-text.json", Mapping::backward, odd, odd_windows},
      {"bunny-gaussians.json", Mapping::forward, odd, odd_windows},
  };
  for (const Case& c : cases) {
    CAPTURE(c.scene);
    CAPTURE(to_string(c.mapping));
    const Scene scene = load_scene(scenes + c.scene, c.sets);
    SceneRenderOptions o;
    o.quiet = true;
    const SceneRender whole = render_scene(scene, c.mapping, o);
    for (const PixelWindow& w : c.windows) {
      CAPTURE(w.x0);
      CAPTURE(w.y0);
      CAPTURE(w.x1);
      CAPTURE(w.y1);
      o.window = w;
      const SceneRender part = render_scene(scene, c.mapping, o);
      REQUIRE(part.color.width() == w.width());
      REQUIRE(part.color.height() == w.height());
      CHECK(differing(whole, part, w, scene.camera.width) == 0);
      CHECK(part.stats["window"] == nlohmann::json{w.x0, w.y0, w.x1, w.y1});
      // A forward window samples only the faces whose splats may reach it: fewer than the whole.
      if (c.mapping == Mapping::forward && c.scene == "bunny-text.json" && w.width() < scene.camera.width) {
        CHECK(part.stats["objects"][0]["faces_outside_window"].get<uint64_t>() > 0);
        CHECK(part.stats["samples"].get<uint64_t>() < whole.stats["samples"].get<uint64_t>());
      }
    }
  }
}

TEST_CASE(
    "a window of the reference is the whole reference's pixels, its pixel filter's neighbours included") {
  const Scene scene = load_scene(std::string(SPLAT_SOURCE_DIR) + "/scenes/bunny-text.json",
                                 {"camera.width=200", "camera.height=160"});
  ReferenceOptions o;
  o.spp = 3;
  o.quiet = true;
  const ReferenceRender whole = render_reference(scene, o);
  o.window = {50, 40, 130, 99};
  const ReferenceRender part = render_reference(scene, o);
  size_t n = 0;
  for (int y = 40; y < 99; ++y)
    for (int x = 50; x < 130; ++x)
      for (int c = 0; c < 4; ++c) n += whole.color.at(x, y)[c] != part.color.at(x - 50, y - 40)[c];
  CHECK(n == 0);
  CHECK(part.covered == cropped(whole.covered, o.window, 200));
}

TEST_CASE("windows are read as x0,y0,x1,y1 and must hold pixels inside the image") {
  CHECK(parse_pixel_window("3,4,10,20", "--window") == PixelWindow{3, 4, 10, 20});
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(message([] { parse_pixel_window("3,4,10", "--window"); }) ==
        "--window: '3,4,10' is not a window: give x0,y0,x1,y1, four integers (pixels [x0, x1) x [y0, y1))");
  CHECK(message([] { parse_pixel_window("3,4,10,20,1", "--window"); }).find("is not a window") !=
        std::string::npos);
  CHECK(message([] { parse_pixel_window("10,4,10,20", "--window"); }) ==
        "--window: window 10,4,10,20 holds no pixel: x1 must exceed x0 and y1 exceed y0");
  CHECK(message([] {
          require_window_inside({0, 0, 513, 10}, 512, 512, "--window");
        }) == "--window: window 0,0,513,10 reaches outside the 512x512 image");
}

TEST_SUITE_END();
