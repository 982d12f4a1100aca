/// `splat scene MODEL -o scene.json`: writes the scene a model renders with when given alone
/// (splat/scene/model_scene.hpp), to edit. Its one path is written relative to the scene's
/// folder, so rendering it gives the same image as rendering the model.

#include <filesystem>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "splat/app/commands.hpp"
#include "splat/scene/model_scene.hpp"

namespace splat {

namespace {

namespace fs = std::filesystem;

struct SceneCliOptions {
  std::string model, output;
};

int run_scene(const SceneCliOptions& o) {
  if (!is_model_file(o.model))
    usage_error("scene MODEL",
                "'{}' is not a model file (OBJ, PLY, OFF, STL, OM, glTF, XYZ, Gaussian splats, or a format "
                "Assimp reads)",
                o.model);
  nlohmann::json scene = model_scene_json(o.model, true);
  // The object names the model by its file name, and a camera its file, against the model's
  // folder: against the scene's instead.
  const fs::path folder = fs::absolute(fs::path(o.output)).parent_path(),
                 model_folder = fs::absolute(fs::path(o.model)).parent_path();
  auto rebase = [&](nlohmann::json& path) {
    path = fs::relative((model_folder / path.get<std::string>()).lexically_normal(), folder).generic_string();
  };
  for (const char* kind : {"mesh", "points", "gaussians"})
    if (scene["objects"][0].contains(kind)) rebase(scene["objects"][0][kind]["file"]);
  if (scene["camera"].contains("from")) rebase(scene["camera"]["from"]);
  write_file_atomic(o.output, scene.dump(2) + "\n");
  return 0;
}

}  // namespace

Command add_scene_command(CLI::App& app) {
  auto o = std::make_shared<SceneCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "scene", "write the scene a model file renders with alone (its camera framing it), to edit");
  sub->add_option(
         "model", o->model,
         "a model file: OBJ, PLY, OFF, STL, OM, glTF 2.0 (.gltf, .glb), XYZ, Gaussian splats (3DGS .ply, "
         ".splat)")
      ->required();
  sub->add_option("-o,--output", o->output, "the scene file to write (JSON)")->required();
  return [o] { return run_scene(*o); };
}

const CommandRegistration registered_scene{100, add_scene_command};

}  // namespace splat
