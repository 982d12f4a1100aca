#pragma once
/// Where a request's scene comes from, read once: a scene or model file, a scene's JSON text (a
/// Python dict), or a render's own file, whose metadata holds the JSON it was rendered from.

#include <string>
#include <vector>

#include "splat/jobs/caller.hpp"
#include "splat/scene/scene.hpp"

namespace splat {

struct SceneRequest {
  std::string path;               ///< a scene file (.json) or a model file; or
  std::string text, base;         ///< a scene's JSON, its relative paths resolving against `base`; or
  std::string from_render;        ///< a render's file (EXR or PNG) that carries splat:scene_json
  std::vector<std::string> sets;  ///< PATH=VALUE overrides, in order
};

struct SceneSource {
  std::string given;     ///< the path as the caller gave it ("<dict>" for text)
  std::string absolute;  ///< the scene file, absolute: what a render's provenance records
  SceneDocument document;
};

/// Reads the scene once. A UsageError unless exactly one of path, text and from_render is given.
SceneSource read_scene(const SceneRequest& request, Caller caller);

}  // namespace splat
