/// A scene's objects made once per process (splat/scene/object_cache.hpp): reused while the
/// scene's objects and every file they were read from are unchanged, made again otherwise.

#include <doctest/doctest.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "core/image/image_io.hpp"
#include "helpers.hpp"
#include "splat/render/render_scene.hpp"
#include "splat/scene/object_cache.hpp"
#include "splat/scene/scene.hpp"

using namespace splat;
namespace fs = std::filesystem;

TEST_SUITE_BEGIN("unit");

namespace {

// A quad with an MTL whose map_Kd is a 4x4 PNG of one grey `v`.
void write_model(const std::string& d, float v, const char* kd = "1 1 1") {
  write_image(d + "/tex.png", Image(4, 4, Rgba{v, v, v, 1}), {});
  std::ofstream(d + "/quad.mtl") << "newmtl m\nKd " << kd << "\nmap_Kd tex.png\n";
  std::ofstream(d + "/quad.obj") << "mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n"
                                    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl m\nf 1/1 2/2 3/3 4/4\n";
}

Scene quad_scene(const std::string& d, const std::string& extra = "") {
  return parse_scene_text(R"({"camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "width": 32, "height": 32},
    "shading": {"model": "none"}, "objects": [{"mesh": {"file": "quad.obj"})" +
                              extra + "}]}",
                          d + "/scene.json");
}

// Moves a file's modification time on by a second (a write within the file system's time
// resolution would leave it as it was).
void touch_later(const std::string& path) {
  fs::last_write_time(path, fs::last_write_time(path) + std::chrono::seconds(1));
}

}  // namespace

TEST_CASE("a scene's objects are made once and shared while its files are unchanged") {
  const std::string d = test::temp_folder("object-cache");
  write_model(d, 0.25f);
  const auto first = shared_objects(quad_scene(d));
  const size_t built = objects_built();
  // The same objects from the same file: shared, nothing made again. Other keys (the camera)
  // do not make other objects.
  Scene wider = quad_scene(d);
  wider.camera.width = 64;
  CHECK(shared_objects(quad_scene(d)) == first);
  CHECK(shared_objects(wider) == first);
  CHECK(objects_built() == built);
  // Every file their making read counts: the texture, the MTL, the OBJ.
  for (const char* file : {"tex.png", "quad.mtl", "quad.obj"}) {
    CAPTURE(file);
    const auto before = shared_objects(quad_scene(d));
    touch_later(d + "/" + file);
    const auto after = shared_objects(quad_scene(d));
    CHECK(after != before);
    CHECK(shared_objects(quad_scene(d)) == after);
  }
  // Another scene's objects are made, and the first's again after them (one scene is kept).
  const size_t before_other = objects_built();
  const auto other = shared_objects(quad_scene(d, R"(, "transform": {"scale": 2})"));
  const auto again = shared_objects(quad_scene(d));
  CHECK(other != again);
  CHECK(objects_built() == before_other + 2);
}

TEST_CASE("a render after a texture's change shows the new texture, not the kept one") {
  const std::string d = test::temp_folder("object-cache-render");
  write_model(d, 0.25f);
  SceneRenderOptions o;
  o.quiet = true;
  const SceneRender a = render_scene(quad_scene(d), Mapping::backward, o);
  write_model(d, 0.75f);  // the same size: the modification time tells the change
  touch_later(d + "/tex.png");
  const SceneRender b = render_scene(quad_scene(d), Mapping::backward, o);
  const Rgba ca = a.color.at(16, 16), cb = b.color.at(16, 16);
  CHECK(ca.r == doctest::Approx(0.25).epsilon(0.01));
  CHECK(cb.r == doctest::Approx(0.75).epsilon(0.01));
}
