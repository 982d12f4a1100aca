#pragma once
/// A model file rendered without a scene (`splat render model.glb`): the scene that frames it
/// (a Gaussian splat capture: its cameras.json's camera 0, docs/gaussians.md).
/// The model's own materials and UVs (a checker on spherical UVs where it has neither, said on
/// stderr), a camera looking at its bounds' centre from a fixed three-quarter view at the default
/// field of view, the default light. read_scene_document gives it for a model's path, so
/// every caller that reads scenes (render, reference, study, compare, Python) takes models too;
/// `splat scene MODEL -o scene.json` writes it to edit.

#include <string>

#include <nlohmann/json.hpp>

namespace splat {

/// True for the files splat reads as models (by extension): OBJ, PLY, OFF, STL, OM, glTF 2.0,
/// XYZ points, .splat Gaussians (a PLY is a mesh, a cloud or 3DGS Gaussians by its header).
bool is_model_file(const std::string& path);

/// The scene of a model: its one object names the model by its file name, so relative to the
/// model's own folder as a scene's paths are. `say`: the notes (a checker put on it) go to stderr.
nlohmann::json model_scene_json(const std::string& path, bool say);

}  // namespace splat
