#include "splat/scene/scene_objects.hpp"

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/filter_registry.hpp"
#include "core/memory_budget.hpp"
#include "core/procedural.hpp"
#include "mesh/load.hpp"
#include "mesh/shapes.hpp"

namespace splat {

std::vector<SceneObject> build_objects(const Scene& scene) {
  std::vector<SceneObject> objects;
  for (const ObjectDesc& d : scene.objects) {
    SceneObject o;
    o.where = d.where;
    if (d.mesh.is_file) {
      o.mesh = load_mesh(d.mesh.file, &o.report);
    } else {
      o.mesh = std::move(*shape_registry().create(d.mesh.shape));
      o.report.faces_read = o.mesh.face_count();
    }
    if (d.uv.source == UvSource::file && !o.mesh.has_uvs())
      input_error(d.where + "/uv/source",
                  "the mesh has no UVs of its own: use planar, spherical or cylindrical");
    transform(o.mesh, d.scale, d.rotate_deg, d.translate);
    generate_uvs(o.mesh, d.uv);
    Image image = d.texture.is_file ? read_image(d.texture.file, d.texture.colorspace).image
                                    : procedural_registry().create(d.texture.procedural)->generate();
    o.texture = Texture(std::move(image), d.address);
    objects.push_back(std::move(o));
  }
  return objects;
}

PreparedScene::PreparedScene(const Scene& scene, const std::string& filter_override,
                             const std::string& override_where, int threads)
    : camera(scene.camera, scene.file + ":/camera"),
      filter_spec(filter_override.empty() ? scene.render.filter : filter_override),
      filter_where(filter_override.empty() ? scene.render.filter_where : override_where),
      filter(make_filter(filter_spec, filter_where)) {
  // Per pixel, an upper bound: the G-buffer (8 bytes), the color (16) and one more image while
  // a later object renders (16), depth and normal AOVs (16), the output's conversion buffer
  // (4), forward mapping's weight, count and guard (9), with a wide margin for the AOVs a study
  // writes.
  check_memory_budget(static_cast<double>(scene.camera.width) * scene.camera.height *
                          (104.0 + 16.0 * static_cast<double>(scene.objects.size())),
                      scene.file + ":/camera",
                      fmt::format("a {}x{} render", scene.camera.width, scene.camera.height));
  Stopwatch setup;
  objects = build_objects(scene);
  for (const SceneObject& o : objects) meshes.push_back(&o.mesh);
  setup_seconds = setup.seconds();
  Stopwatch raster;
  gbuffer = rasterize(camera, meshes, raster_stats, threads);
  raster_seconds = raster.seconds();
}

nlohmann::json object_stats(const SceneObject& o) {
  return {{"where", o.where},
          {"mesh", o.mesh.to_string()},
          {"faces_read", o.report.faces_read},
          {"faces_dropped",
           {{"degenerate", o.report.degenerate},
            {"non_finite", o.report.non_finite},
            {"duplicate", o.report.duplicate}}},
          {"texture", o.texture.to_string()}};
}

}  // namespace splat
