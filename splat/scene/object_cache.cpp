#include "splat/scene/object_cache.hpp"

#include <atomic>
#include <filesystem>
#include <mutex>
#include <string>

#include "core/base/input_files.hpp"

namespace splat {

namespace {

struct Kept {
  std::string key;
  std::vector<InputFile> files;  ///< what making the objects read
  std::shared_ptr<const std::vector<SceneObject>> objects;
};

std::mutex g_lock;
Kept g_kept;  // under g_lock
std::atomic<size_t> g_built{0};

// Everything build_objects reads of the scene, as text: its objects' descriptions (paths made
// absolute, as the current folder may change between calls) and the file their `where`s name.
std::string objects_key(const Scene& scene) {
  auto path = [](const std::string& p) {
    std::error_code ec;
    const std::filesystem::path a = std::filesystem::absolute(p, ec);
    return p.empty() || ec ? p : a.lexically_normal().string();
  };
  auto spec = [](const Spec& s) { return Json{{"name", s.name}, {"values", s.values}, {"where", s.where}}; };
  auto file = [&](const ObjectFile& f) { return Json{f.given, path(f.file), f.where}; };
  Json objects = Json::array();
  for (const ObjectDesc& d : scene.objects)
    objects.push_back(
        {{"mesh", {d.mesh.is_file, path(d.mesh.file), spec(d.mesh.shape), d.mesh.where}},
         {"points", file(d.points)},
         {"gaussians", file(d.gaussians)},
         {"place",
          {d.scale, d.rotate_deg.x(), d.rotate_deg.y(), d.rotate_deg.z(), d.translate.x(), d.translate.y(),
           d.translate.z()}},
         {"uv",
          {static_cast<int>(d.uv.source), d.uv.axis, d.uv.scale.x(), d.uv.scale.y(), d.uv.offset.x(),
           d.uv.offset.y()}},
         {"texture",
          {d.texture.from_mesh, d.texture.is_file, path(d.texture.file),
           static_cast<int>(d.texture.colorspace), spec(d.texture.procedural), d.texture.where}},
         {"address", {static_cast<int>(d.address.s), static_cast<int>(d.address.t), d.address_given}},
         {"where", d.where}});
  return path(scene.file) + "\n" + objects.dump();
}

}  // namespace

std::shared_ptr<const std::vector<SceneObject>> shared_objects(const Scene& scene) {
  const std::string key = objects_key(scene);
  {
    std::lock_guard<std::mutex> lock(g_lock);
    if (g_kept.objects && g_kept.key == key && unchanged(g_kept.files)) return g_kept.objects;
    g_kept = {};  // another scene's objects, or changed files: not held beside the new ones
  }
  InputFileRecord record;
  auto objects = std::make_shared<const std::vector<SceneObject>>(build_objects(scene));
  ++g_built;
  std::lock_guard<std::mutex> lock(g_lock);
  g_kept = {key, record.files(), objects};
  return objects;
}

size_t objects_built() {
  return g_built.load();
}

}  // namespace splat
