#include "splat/scene/scene_objects.hpp"

#include "splat/scene/object_cache.hpp"

#include <algorithm>
#include <filesystem>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/base/memory_budget.hpp"
#include "core/base/warnings.hpp"
#include "core/filters/filter_registry.hpp"
#include "core/texture/procedural.hpp"
#include "mesh/io/load.hpp"
#include "mesh/io/materials.hpp"
#include "mesh/io/model_parts.hpp"
#include "mesh/raster/surfel_raster.hpp"
#include "mesh/shape/shapes.hpp"

namespace splat {

namespace {

// A mesh with materials as one object per material in use, each with its own texture (map_Kd, or
// a texel of Kd), pyramid and Jacobian scale: the renderers see several textured objects, which
// share the depth pass as any objects of a scene do.
void split_by_material(const ObjectDesc& d, SceneObject&& whole, std::vector<SceneObject>& objects) {
  const TriangleMesh& mesh = whole.mesh;
  if (mesh.material_library.empty())
    input_error(d.texture.where, "no texture given and {} names no material library (mtllib)", d.mesh.file);
  const std::vector<Material> library = read_mtl(mesh.material_library);
  for (size_t id = 0; id < mesh.materials.size(); ++id) {
    SceneObject o;
    o.where = d.where;
    o.report = whole.report;
    o.mesh.positions = mesh.positions;
    for (size_t f = 0; f < mesh.face_count(); ++f) {
      if (mesh.material[f] != static_cast<int>(id)) continue;
      o.mesh.faces.push_back(mesh.faces[f]);
      if (mesh.has_uvs()) o.mesh.uvs.push_back(mesh.uvs[f]);
      if (mesh.has_colors()) o.mesh.colors.push_back(mesh.colors[f]);
      o.mesh.normals.push_back(mesh.normals[f]);
    }
    if (o.mesh.faces.empty()) continue;
    const std::string& name = mesh.materials[id];
    auto m = std::find_if(library.begin(), library.end(), [&](const Material& x) { return x.name == name; });
    // A name the library lacks renders with the default material, as viewers do.
    if (!name.empty() && m == library.end())
      warn(mesh.material_where, fmt::format("usemtl '{}' is not in {}: the default material (white)", name,
                                            mesh.material_library));
    Image image;
    if (m != library.end() && !m->map_kd.empty()) {
      image = read_image(m->map_kd, ColorSpace::automatic).image;
    } else {
      // Kd as a constant texture of 64 x 64 texels (as the `constant` procedural): forward mapping
      // splats its texels, so a single texel would be one splat for the whole face.
      const Vec3 kd = m != library.end() ? m->kd : Vec3(1, 1, 1);
      image =
          Image(64, 64,
                Rgba{static_cast<float>(kd.x()), static_cast<float>(kd.y()), static_cast<float>(kd.z()), 1});
    }
    o.texture = Texture(std::move(image), d.address);
    objects.push_back(std::move(o));
  }
}

// The meshes of a model's parts as one (for a scene texture that overrides their materials).
TriangleMesh merged(const std::vector<ModelPart>& parts) {
  TriangleMesh m;
  for (const ModelPart& p : parts) {
    const int base = static_cast<int>(m.positions.size());
    m.positions.insert(m.positions.end(), p.mesh.positions.begin(), p.mesh.positions.end());
    for (auto f : p.mesh.faces) m.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
    if (p.mesh.has_uvs()) m.uvs.insert(m.uvs.end(), p.mesh.uvs.begin(), p.mesh.uvs.end());
    m.normals.insert(m.normals.end(), p.mesh.normals.begin(), p.mesh.normals.end());
  }
  if (m.uvs.size() != m.faces.size()) m.uvs.clear();  // a part without UVs: none from the file
  // Colours where any part has them: white corners for the parts without (times the texture).
  if (std::any_of(parts.begin(), parts.end(), [](const ModelPart& p) { return p.mesh.has_colors(); }))
    for (const ModelPart& p : parts) {
      if (p.mesh.has_colors())
        m.colors.insert(m.colors.end(), p.mesh.colors.begin(), p.mesh.colors.end());
      else
        m.colors.resize(m.colors.size() + p.mesh.face_count(), {Vec3(1, 1, 1), Vec3(1, 1, 1), Vec3(1, 1, 1)});
    }
  return m;
}

// An object's mesh made ready: its UVs checked or generated, moved into the world.
// A uniform texture (a glTF factor alone, or the white of vertex colours alone) reads alike
// through any chart: a mesh without UVs then gets planar ones.
void place(const ObjectDesc& d, TriangleMesh& mesh, bool uniform_texture = false) {
  UvSpec uv = d.uv;
  if (uniform_texture && uv.source == UvSource::file && !mesh.has_uvs()) uv.source = UvSource::planar;
  if (uv.source == UvSource::file && !mesh.has_uvs())
    input_error(d.where + "/uv/source",
                "the mesh has no UVs of its own: use planar, spherical or cylindrical");
  // Forward would sample no texel on such a mesh, backward one texel's colour everywhere.
  if (uv.source == UvSource::file && !uniform_texture && !has_uv_area(mesh))
    input_error(d.where + "/uv/source",
                "the mesh's UVs have no area (every face's UV triangle is a point or a line): use planar, "
                "spherical or cylindrical");
  transform(mesh, d.scale, d.rotate_deg, d.translate);
  generate_uvs(mesh, uv);
}

// A model read as parts (glTF, or a format left to Assimp): one object per part with its
// material's texture and wrap mode, or, under a scene texture, one object of all of them.
void part_objects(const ObjectDesc& d, std::vector<SceneObject>& objects) {
  std::vector<ModelPart> parts = load_model_parts(d.mesh.file);
  if (!d.texture.from_mesh) {
    SceneObject o;
    o.where = d.where;
    o.mesh = merged(parts);
    for (const ModelPart& p : parts) o.report.faces_read += p.report.faces_read;
    place(d, o.mesh);
    Image image = d.texture.is_file ? read_image(d.texture.file, d.texture.colorspace).image
                                    : procedural_registry().create(d.texture.procedural)->generate();
    o.texture = Texture(std::move(image), d.address);
    objects.push_back(std::move(o));
    return;
  }
  for (ModelPart& p : parts) {
    SceneObject o;
    o.where = d.where;
    o.report = p.report;
    o.mesh = std::move(p.mesh);
    // A scene's `address` beside the model's own samplers replaces them (said in docs/scene-format.md).
    o.texture = Texture(std::move(p.base_color), d.address_given ? d.address : p.address);
    place(d, o.mesh, o.texture.is_uniform());
    objects.push_back(std::move(o));
  }
}

}  // namespace

std::vector<SceneObject> build_objects(const Scene& scene) {
  std::vector<SceneObject> objects;
  for (const ObjectDesc& d : scene.objects) {
    if (d.points.given) {
      SceneObject o;
      o.where = d.where;
      o.is_points = true;
      o.cloud = read_point_cloud(d.points.file, &o.cloud_report);
      transform(o.cloud, d.scale, d.rotate_deg, d.translate);
      o.tree = build_surfel_tree(o.cloud);
      objects.push_back(std::move(o));
      continue;
    }
    if (d.mesh.is_file && is_part_model(d.mesh.file)) {
      part_objects(d, objects);
      continue;
    }
    SceneObject o;
    o.where = d.where;
    if (d.mesh.is_file) {
      o.mesh = load_mesh(d.mesh.file, &o.report);
    } else {
      o.mesh = std::move(*shape_registry().create(d.mesh.shape));
      o.report.faces_read = o.mesh.face_count();
    }
    // A mesh of vertex colours alone (no texture, no materials) renders its colours: the texture
    // is a white constant, which any chart samples alike, so without UVs a planar one serves.
    const bool colors_alone =
        d.texture.from_mesh && o.mesh.has_colors() && o.mesh.materials.empty() && o.mesh.texture_file.empty();
    place(d, o.mesh, colors_alone);
    if (colors_alone) {
      o.texture = Texture(Image(64, 64, Rgba{1, 1, 1, 1}), d.address);
      objects.push_back(std::move(o));
      continue;
    }
    if (d.texture.from_mesh && !o.mesh.texture_file.empty()) {
      if (!std::filesystem::exists(o.mesh.texture_file))
        input_error(o.mesh.material_where, "TextureFile '{}' does not exist", o.mesh.texture_file);
      o.texture = Texture(read_image(o.mesh.texture_file, ColorSpace::automatic).image, d.address);
      objects.push_back(std::move(o));
      continue;
    }
    if (d.texture.from_mesh) {
      if (o.mesh.materials.empty())
        input_error(d.texture.where,
                    "required: {} names no materials (OBJ mtllib and usemtl, PLY comment TextureFile)",
                    d.mesh.file);
      split_by_material(d, std::move(o), objects);
      continue;
    }
    Image image = d.texture.is_file ? read_image(d.texture.file, d.texture.colorspace).image
                                    : procedural_registry().create(d.texture.procedural)->generate();
    o.texture = Texture(std::move(image), d.address);
    objects.push_back(std::move(o));
  }
  for (SceneObject& o : objects)
    if (!o.is_points) o.connectivity = mesh_connectivity(o.mesh);
  return objects;
}

namespace {

// The scene's objects (shared_objects), once the frame's buffers are known to fit; the seconds
// their making took (0 where they were kept from a render before).
std::shared_ptr<const std::vector<SceneObject>> checked_objects(const Scene& scene, const PixelWindow& frame,
                                                                double& seconds) {
  // Per pixel, an upper bound: the G-buffer (8 bytes), the color (16) and one more image while
  // a later object renders (16), depth and normal AOVs (16), the output's conversion buffer
  // (4), forward mapping's weight, count and guard (9), with a wide margin for the AOVs a study
  // writes.
  check_memory_budget(static_cast<double>(frame.width()) * frame.height() *
                          (104.0 + 16.0 * static_cast<double>(scene.objects.size())),
                      scene.file + ":/camera", fmt::format("a {}x{} render", frame.width(), frame.height()));
  Stopwatch setup;
  auto objects = shared_objects(scene);
  seconds = setup.seconds();
  return objects;
}

}  // namespace

PreparedScene::PreparedScene(const Scene& scene, const std::string& filter_override,
                             const std::string& override_where, int threads,
                             const PixelWindow& frame_or_whole)
    : camera(scene.camera, scene.file + ":/camera"),
      frame(camera.window_or_whole(frame_or_whole)),
      filter_spec(filter_override.empty() ? scene.render.filter : filter_override),
      filter_where(filter_override.empty() ? scene.render.filter_where : override_where),
      filter(make_filter(filter_spec, filter_where)),
      shared(checked_objects(scene, frame, setup_seconds)),
      objects(*shared) {
  for (const SceneObject& o : objects) meshes.push_back(&o.mesh);
  Stopwatch raster;
  gbuffer = rasterize(camera, meshes, raster_stats, threads, frame);
  // Point clouds' discs join the depth pass (visibility splatting, docs/points.md): the nearest
  // ray-disc hit where it is nearer than the meshes; no face is seen there.
  const SurfelRaster surfels = rasterize_clouds(camera, object_clouds(objects), threads, frame);
  for (size_t i = 0; i < surfels.depth.size(); ++i)
    if (surfels.depth[i] < gbuffer.depth[i]) gbuffer.depth[i] = surfels.depth[i], gbuffer.face[i] = -1;
  raster_seconds = raster.seconds();
}

std::vector<const PointCloud*> object_clouds(const std::vector<SceneObject>& objects) {
  std::vector<const PointCloud*> clouds;
  for (const SceneObject& o : objects) clouds.push_back(o.is_points ? &o.cloud : nullptr);
  return clouds;
}

void require_meshes_only(const Scene& scene, const std::string& what) {
  for (const ObjectDesc& d : scene.objects)
    if (d.points.given)
      usage_error(d.points.where, "{} renders meshes only: render the point cloud with --mapping forward",
                  what);
}

nlohmann::json object_stats(const SceneObject& o) {
  if (o.is_points)
    return {{"where", o.where},
            {"points", o.cloud.size()},
            {"format", o.cloud_report.format},
            {"normals", o.cloud_report.normals},
            {"colors", o.cloud_report.colors},
            {"radii", o.cloud_report.radii}};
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
