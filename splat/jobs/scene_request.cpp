#include "splat/jobs/scene_request.hpp"

#include <filesystem>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/image/image_io.hpp"

namespace splat {

namespace fs = std::filesystem;

SceneSource read_scene(const SceneRequest& r, Caller caller) {
  const int given = !r.path.empty() + !r.text.empty() + !r.from_render.empty();
  if (given != 1 && caller == Caller::command_line)
    usage_error("render", "give exactly one of SCENE and --scene-from FILE");
  if (given != 1) usage_error("scene", "give exactly one of scene (a path or a dict) and scene_from");
  SceneSource s;
  if (!r.from_render.empty()) {
    // The scene's relative paths resolve against the scene file the render was made from.
    require_readable_file(r.from_render);  // read_metadata reads a missing file as ""
    const std::string text = read_metadata(r.from_render, "splat:scene_json");
    s.absolute = read_metadata(r.from_render, "splat:scene");
    if (text.empty() || s.absolute.empty())
      input_error(r.from_render, "carries no splat:scene_json: it was not written by splat render");
    s.given = r.from_render;
    s.document = parse_scene_document(text, s.absolute, r.sets);
  } else if (!r.text.empty()) {
    s.given = "<dict>";
    s.absolute = (fs::path(r.base) / "<dict>.json").string();
    s.document = parse_scene_document(r.text, s.absolute, r.sets);
  } else {
    s.given = r.path;
    s.absolute = fs::absolute(r.path).lexically_normal().string();
    s.document = read_scene_document(r.path, r.sets);
  }
  return s;
}

}  // namespace splat
