#pragma once
/// A scene's objects made once per process (docs/cluster.md, "A worker loads a scene once"): a
/// render whose scene has the objects of the render before it (the same descriptions of its
/// objects, and every input file their making read unchanged in size and modification time) shares that
/// render's meshes, textures, pyramids and clouds instead of making them again. So a Dask worker's tiles, a
/// study's renders and a batch's jobs of one scene load it once.

#include <memory>
#include <vector>

#include "splat/scene/scene_objects.hpp"

namespace splat {

/// build_objects(scene), or the objects of the last call whose scene described the same objects
/// (every field of Scene::objects, and the scene's file), where none of the files read for them has changed
/// since. One scene's objects are kept: a call for another drops them first (a render in flight keeps its
/// own).
std::shared_ptr<const std::vector<SceneObject>> shared_objects(const Scene& scene);

/// How many calls of shared_objects made their objects (the rest reused them): for the tests.
size_t objects_built();

}  // namespace splat
