/// `splat render SCENE.json`: renders a scene (docs/design.md section 9). EXR output is linear float with
/// R, G, B, A (coverage) and the requested AOVs as channels Z and N.X, N.Y, N.Z; PNG output is
/// the sRGB color, and each requested AOV also goes to OUT.<aov>.png in false color with its value
/// range in the file's metadata ("splat:range").

#include <filesystem>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/geometry/pixel_window.hpp"
#include "core/image/image_io.hpp"
#include "mesh/camera.hpp"
#include "splat/app/commands.hpp"
#include "splat/render/aov_images.hpp"
#include "splat/render/render_scene.hpp"
#include "splat/scene/scene.hpp"
#include "splat/version.hpp"

namespace splat {

namespace fs = std::filesystem;

namespace {

struct RenderCliOptions {
  std::string scene, scene_from, output = "render.png", mapping, filter, aov, stats_json, window;
  std::vector<std::string> sets;
  int threads = 0;
  bool quiet = false;
};

// The scene to render and its JSON with every override applied: from the scene file, or from a
// render's own file (--scene-from), whose metadata holds both the JSON and the scene file's path
// (against which the scene's relative paths resolve).
struct SceneSource {
  std::string path;  ///< the scene file, absolute
  nlohmann::json json;
  Scene scene;
};

SceneSource scene_source(const RenderCliOptions& o) {
  if (o.scene.empty() == o.scene_from.empty())
    usage_error("render", "give exactly one of SCENE and --scene-from FILE");
  SceneSource src;
  if (!o.scene_from.empty()) {
    require_readable_file(o.scene_from);
    const std::string text = read_metadata(o.scene_from, "splat:scene_json");
    src.path = read_metadata(o.scene_from, "splat:scene");
    if (text.empty() || src.path.empty())
      input_error(o.scene_from, "carries no splat:scene_json: it was not written by splat render");
    src.scene = parse_scene_text(text, src.path, o.sets);
    src.json = nlohmann::json::parse(text);
    for (const std::string& a : o.sets) apply_override(src.json, a);
  } else {
    src.path = fs::absolute(o.scene).lexically_normal().string();
    src.scene = load_scene(o.scene, o.sets);
    src.json = load_scene_json(o.scene, o.sets);
  }
  return src;
}

// 4x4 as EXR stores it (row vectors: p' = p M), from a matrix for column vectors.
std::array<float, 16> row_vector_layout(const Eigen::Matrix4d& m) {
  std::array<float, 16> a{};
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a[4 * r + c] = static_cast<float>(m(c, r));
  return a;
}

// Provenance (docs/cli.md, "What a render's file says"): the tool and version, the scene as
// rendered (every override, the mapping and the filter resolved), the policies, and the camera
// as OpenEXR's worldToCamera and worldToNDC: camera space x right, y up, looking down -z; NDC
// x, y in [0, 1] over the image (y down) and z = 1 / depth.
void add_provenance(const SceneSource& src, const Scene& scene, const SceneRender& r, WriteOptions& wo) {
  nlohmann::json json = src.json;
  json["render"]["mapping"] = to_string(scene.render.mapping);
  json["render"]["filter"] = r.stats["filter"];
  wo.metadata = {{"Software", fmt::format("splat {}", version())},
                 {"splat:scene", src.path},
                 {"splat:scene_json", json.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)},
                 {"splat:mapping", to_string(scene.render.mapping)},
                 {"splat:filter", r.stats["filter"].get<std::string>()},
                 {"splat:normalization", to_string(scene.render.normalization)},
                 {"splat:visibility", to_string(scene.render.visibility)}};
  if (r.stats.contains("window")) {
    const auto& w = r.stats["window"];
    wo.metadata.emplace_back("splat:window", fmt::format("{},{},{},{}", w[0].get<int>(), w[1].get<int>(),
                                                         w[2].get<int>(), w[3].get<int>()));
    wo.metadata.emplace_back("splat:image_size",
                             fmt::format("{}x{}", scene.camera.width, scene.camera.height));
  }
  const Camera camera(scene.camera, scene.file + ":/camera");
  Eigen::Matrix4d world_to_camera = Eigen::Matrix4d::Identity();
  for (int c = 0; c < 3; ++c)
    world_to_camera.block<3, 1>(0, c) =
        camera.to_camera(scene.camera.eye + Vec3::Unit(c)) - camera.to_camera(scene.camera.eye);
  world_to_camera.block<3, 1>(0, 3) = camera.to_camera(Vec3::Zero());
  Eigen::Matrix4d to_ndc = Eigen::Matrix4d::Zero();  // camera space to (x d / W, y d / H, 1, d)
  const Mat3 k = camera.k();
  to_ndc.block<1, 3>(0, 0) = k.row(0) / camera.width();
  to_ndc.block<1, 3>(1, 0) = k.row(1) / camera.height();
  to_ndc(2, 3) = 1;
  to_ndc.block<1, 3>(3, 0) = k.row(2);
  wo.matrices = {{"worldToCamera", row_vector_layout(world_to_camera)},
                 {"worldToNDC", row_vector_layout(to_ndc * world_to_camera)}};
}

int run_render(const RenderCliOptions& o) {
  if (!can_write_image(o.output)) usage_error("-o", "no image format for '{}'", o.output);
  const SceneSource src = scene_source(o);
  Scene scene = src.scene;
  if (!o.mapping.empty()) scene.render.mapping = parse_mapping(o.mapping, "--mapping");
  const bool forward = scene.render.mapping == Mapping::forward;
  std::vector<std::string> aov_list;
  std::stringstream aov_text(o.aov);
  for (std::string a; std::getline(aov_text, a, ',');) aov_list.push_back(a);
  const std::vector<std::string> aovs = parse_aovs(aov_list, forward, "--aov");

  SceneRenderOptions ro;
  ro.filter_spec = o.filter;
  ro.filter_where = "--filter";
  ro.threads = o.threads;
  ro.quiet = o.quiet;
  ro.planes = planes_for_aovs(aovs);
  if (!o.window.empty()) ro.window = parse_pixel_window(o.window, "--window");
  SceneRender r = render_scene(scene, ro);

  Stopwatch writing;
  WriteOptions wo;
  add_provenance(src, scene, r, wo);
  const bool exr = is_float_format(o.output);
  if (exr) {
    wo.channels = 4;
    wo.extra = aov_channels(r, aovs);
  } else {
    wo.channels = 3;
  }
  write_image(o.output, r.color, wo);
  if (!exr) {
    const fs::path out(o.output);
    for (const std::string& a : aovs)
      write_false_color((out.parent_path() / (out.stem().string() + "." + a + ".png")).string(), r, a);
  }
  r.stats["seconds"]["write"] = writing.seconds();
  r.stats["scene"] = src.path;
  r.stats["output"] = o.output;
  if (!o.stats_json.empty())
    write_file_atomic(o.stats_json,
                      r.stats.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  return 0;
}

}  // namespace

Command add_render_command(CLI::App& app) {
  auto o = std::make_shared<RenderCliOptions>();
  CLI::App* sub = app.add_subcommand("render", "render a scene file (backward or forward mapping)");
  sub->add_option("scene", o->scene, "scene file (JSON, version 1)");
  sub->add_option("--scene-from", o->scene_from,
                  "instead of SCENE: the scene a render's own file (EXR or PNG) says it was made from");
  sub->add_option("-o,--output", o->output,
                  "output image: PNG (color, AOVs beside it) or EXR (all channels)");
  sub->add_option("--mapping", o->mapping, "backward (per-pixel resampling) or forward (splatting)");
  sub->add_option("--filter", o->filter, "filter SPEC, overriding the scene's render.filter");
  sub->add_option("--set", o->sets, "PATH=VALUE: override one scene value, e.g. camera.width=1024");
  sub->add_option("--aov", o->aov,
                  "extra outputs: depth,normal,alpha; forward also weight,leakage,count,guarded");
  sub->add_option("--window", o->window,
                  "x0,y0,x1,y1: render only pixels [x0, x1) x [y0, y1) of the camera's image, the same "
                  "bytes as those pixels of the whole render");
  sub->add_option("--threads", o->threads, "threads (0: all cores)")->check(CLI::Range(0, 1024));
  sub->add_option("--stats-json", o->stats_json, "write timings and counters to this JSON file");
  sub->add_flag("--quiet", o->quiet, "no progress line");
  return [o] { return run_render(*o); };
}

const CommandRegistration registered_render{10, add_render_command};

}  // namespace splat
