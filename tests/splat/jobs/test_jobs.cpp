// The requests every front end shares (splat/jobs/): a scene read once from any of its three
// sources, errors named as the caller spells the option, and a job's file carrying the scene it
// was rendered from.

#include <doctest/doctest.h>

#include <filesystem>

#include "core/base/error.hpp"
#include "helpers.hpp"
#include "splat/jobs/render_job.hpp"
#include "splat/jobs/warp_job.hpp"

namespace splat {

namespace {

std::string scene_file(const char* name) {
  return std::string(SPLAT_SOURCE_DIR) + "/scenes/" + name + ".json";
}

// The UsageError's whole message of `run`.
template <class F>
std::string usage_message(F&& run) {
  try {
    run();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_SUITE_BEGIN("unit");

TEST_CASE("a scene request reads exactly one source, and a render's file gives its scene back") {
  CHECK(option_name(Caller::command_line, "splat-support") == "--splat-support");
  CHECK(option_name(Caller::python, "splat-support") == "splat_support");
  CHECK(usage_message([] { read_scene({}, Caller::command_line); }) ==
        "render: give exactly one of SCENE and --scene-from FILE");
  CHECK(usage_message([] { read_scene({.path = "a.json", .text = "{}"}, Caller::python); }) ==
        "scene: give exactly one of scene (a path or a dict) and scene_from");

  // A path and the same file's text with its folder as base are the same scene.
  const std::string path = scene_file("occlusion");
  const std::vector<std::string> sets = {"camera.width=48", "camera.height=36"};
  const SceneSource from_path = read_scene({.path = path, .sets = sets}, Caller::command_line);
  CHECK(from_path.absolute == std::filesystem::absolute(path).lexically_normal().string());
  CHECK(from_path.document.json["camera"]["width"] == 48);  // the overrides are in the JSON
  CHECK(from_path.document.scene.camera.width == 48);

  // A render's file names the scene it was made from (its JSON with the overrides, the mapping
  // and the filter resolved): rendering from it again gives the same bytes.
  const std::string dir = test::temp_folder("jobs");
  RenderRequest q;
  q.scene = {.path = path, .sets = sets};
  q.mapping = "forward";
  q.quiet = true;
  RenderJob first = run_render(q);
  write_render(first, dir + "/a.exr", "");
  RenderRequest again;
  again.scene.from_render = dir + "/a.exr";
  again.quiet = true;
  const RenderJob second = run_render(again);
  CHECK(second.source.absolute == from_path.absolute);
  CHECK(second.scene.render.mapping == Mapping::forward);
  CHECK(second.scene.camera.width == 48);
  CHECK(test::max_abs_diff(first.render.color, second.render.color) == 0);
}

TEST_CASE("a job's errors name the option as its caller spells it") {
  RenderRequest r;
  r.scene.path = scene_file("plane-checker");
  r.mapping = "fwd";
  CHECK(usage_message([&] { run_render(r); }).rfind("--mapping: ", 0) == 0);
  r.caller = Caller::python;
  CHECK(usage_message([&] { run_render(r); }).rfind("mapping: ", 0) == 0);

  WarpRequest w;
  w.image = test::noise_image(8, 8);
  w.homography = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  w.mapping = "forward";
  w.splat_support = "kernal";
  CHECK(usage_message([&] { WarpJob job(w); }).rfind("--splat-support: ", 0) == 0);
  w.caller = Caller::python;
  CHECK(usage_message([&] { WarpJob job(w); }).rfind("splat_support: ", 0) == 0);
  w.splat_support = "footprint";
  w.corners = {0, 0, 8, 0, 8, 8, 0, 8};
  CHECK(usage_message([&] { WarpJob job(w); }) == "homography: give exactly one of homography and corners");
}

TEST_CASE("a warp job in memory is the warp of its texture") {
  // The identity by corners and by matrix, from memory: jsinc interpolates, so the image comes
  // back to a rounding of its normalization.
  WarpRequest w;
  w.image = test::noise_image(16, 12);
  w.channels = 4;
  w.corners = {0, 0, 16, 0, 16, 12, 0, 12};
  const WarpOutput by_corners = WarpJob(w).run();
  w.corners.clear();
  w.homography = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const WarpOutput by_matrix = WarpJob(w).run();
  CHECK(test::max_abs_diff(by_corners.image, by_matrix.image) <= 1e-6);
  CHECK(test::max_abs_diff(by_matrix.image, w.image) <= 2.5e-7);
  w.width = 8, w.height = 6;
  CHECK(WarpJob(w).run().image.width() == 8);
}

TEST_SUITE_END();

}  // namespace splat
