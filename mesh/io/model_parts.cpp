#include "mesh/io/model_parts.hpp"

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "mesh/io/assimp_file.hpp"
#include "mesh/io/gltf.hpp"

namespace splat {

bool is_own_reader_extension(const std::string& e) {
  for (const char* m : {".obj", ".ply", ".off", ".stl", ".stla", ".stlb", ".om", ".xyz", ".splat", ".json"})
    if (e == m) return true;
  return false;
}

bool is_part_model(const std::string& path) {
  if (is_gltf_file(path)) return true;
  const std::string e = lower_extension(path);
  return !e.empty() && !is_own_reader_extension(e) && assimp_reads(path);
}

std::vector<ModelPart> load_model_parts(const std::string& path) {
  if (is_gltf_file(path)) return load_gltf(path);
  return load_assimp(path)->parts;
}

size_t model_camera_count(const std::string& path) {
  if (is_gltf_file(path)) return gltf_camera_count(path);
  return load_assimp(path)->cameras.size();
}

ModelCamera load_model_camera(const std::string& path, int index) {
  if (is_gltf_file(path)) return load_gltf_camera(path, index);
  const auto model = load_assimp(path);
  if (index < 0 || index >= static_cast<int>(model->cameras.size()))
    input_error(path, "no camera {}: it has {} perspective cameras", index, model->cameras.size());
  return model->cameras[index];
}

std::vector<std::string> model_notes(const std::string& path) {
  if (is_gltf_file(path)) return {};
  return load_assimp(path)->notes;
}

}  // namespace splat
