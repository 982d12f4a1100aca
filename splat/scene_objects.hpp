#pragma once
/// The objects of a scene made ready to render: the mesh (loaded or built, transformed to world
/// space, with its UVs) and the texture (loaded or procedural, with its addressing). Shared by
/// the backward and (later) the forward renderer.

#include <vector>

#include "scene.hpp"
#include "triangle_mesh.hpp"

namespace splat {

struct SceneObject {
  TriangleMesh mesh;
  MeshReport report;
  Texture texture;
  std::string where;
};

std::vector<SceneObject> build_objects(const Scene& scene);

}  // namespace splat
