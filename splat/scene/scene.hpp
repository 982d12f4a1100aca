#pragma once
/// Scene files, version 1 (docs/design.md section 9), parsed once into typed structs. Paths are relative
/// to the scene file. Every value not given takes the default listed in the README.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/base/mapping.hpp"
#include "core/base/params.hpp"
#include "core/image/image_io.hpp"
#include "core/texture/texture.hpp"
#include "mesh/camera/camera.hpp"
#include "mesh/shape/uv.hpp"
#include "splat/scene/render_policies.hpp"

namespace splat {

struct MeshSource {
  bool is_file = false;
  std::string file;  ///< resolved against the scene's folder
  Spec shape;        ///< a shape registry SPEC when !is_file
  std::string where;
};

struct TextureSource {
  /// No texture given: the mesh's own materials (OBJ mtllib/usemtl, their map_Kd or Kd).
  bool from_mesh = false;
  bool is_file = false;
  std::string file;
  ColorSpace colorspace = ColorSpace::automatic;
  Spec procedural;
  std::string where;
};

/// An object that is a file carrying its own colours, in place of a mesh: a surfel cloud
/// (docs/points.md), `"points": {"file": "x.ply"}`, or Gaussian splats (docs/gaussians.md),
/// `"gaussians": {"file": "x.ply"}` (3DGS PLY or .splat).
struct ObjectFile {
  bool given = false;
  std::string file;  ///< resolved against the scene's folder
  std::string where;
};
using PointsSource = ObjectFile;
using GaussiansSource = ObjectFile;

/// What build_objects makes an object from: a field added here joins objects_key
/// (object_cache.cpp), which tells when a scene's objects can be shared.
struct ObjectDesc {
  MeshSource mesh;
  PointsSource points;        ///< given: the object is a cloud, and mesh, uv, texture and address are unused
  GaussiansSource gaussians;  ///< given: the object is Gaussians, and mesh, uv, texture, address unused
  double scale = 1;
  Vec3 rotate_deg = Vec3::Zero(), translate = Vec3::Zero();
  UvSpec uv;
  TextureSource texture;
  Addressing address{Address::wrap};  ///< one mode, or [s, t]
  bool address_given = false;         ///< in the scene: it overrides a model's own samplers (glTF, Assimp)
  std::string where;
};

struct ShadingDesc {
  std::string model = "lambert";  ///< none, lambert, phong
  Vec3 light_dir{0.3, 0.8, 0.5};  ///< towards the light, world space
  double ambient = 0.25, specular = 0.3, shininess = 32;
};

struct RenderDesc {
  Mapping mapping = Mapping::backward;
  std::string filter = "jsinc";
  Visibility visibility = Visibility::mesh_depth;
  Normalization normalization = Normalization::normalize;
  std::string filter_where;
  double depth_tolerance = 0.02;  ///< mesh-depth and fuzzy: relative depth difference still visible
  double min_weight = 1e-3;       ///< |sum w| below this is guarded, not divided by
  SplatSupport splat_support =
      SplatSupport::footprint;  ///< footprint: jsinc's support clipped to the principal box
  /// auto and pyramid: the level of detail, coarser pyramid levels blended in where footprints
  /// pass max_footprint / 2; level0: one sample per texel, footprints clamped to max_footprint.
  ForwardLevels forward_levels = ForwardLevels::automatic;
  /// The level of detail's footprint (texels per pixel along the major axis) where a coarser
  /// level starts to share a point; 0: the filter's max_footprint / 2.
  double lod_footprint = 0;
  /// The screen-space filter of Gaussian splats (splat/gaussians/gaussian_filter.hpp): a SPEC.
  std::string gaussian_filter = "dilate:variance=0.3";
  std::string gaussian_filter_where;
  GaussianModel gaussian_model = GaussianModel::affine;  ///< every Gaussian filter's, and the reference's
};

struct Scene {
  std::string file;
  CameraSpec camera;
  Vec3 background = Vec3::Zero();
  ShadingDesc shading;
  RenderDesc render;
  std::vector<ObjectDesc> objects;
  /// True when the objects are Gaussian splats (a scene holds Gaussians alone or none).
  bool has_gaussians() const { return !objects.empty() && objects[0].gaussians.given; }
};

/// Applies "a.b.0.c=VALUE" (VALUE parsed as JSON, else taken as a string) to a scene's JSON.
void apply_override(nlohmann::json& scene, const std::string& assignment);

/// A scene as read once: its JSON with the overrides applied (what a render's provenance
/// records) and the scene parsed from that JSON.
struct SceneDocument {
  nlohmann::json json;
  Scene scene;
};

/// Reads the file once (a scene file's JSON, or the scene that frames a model file), applies the
/// overrides, parses. InputError with file and JSON pointer (or line and column) on bad input.
SceneDocument read_scene_document(const std::string& path, const std::vector<std::string>& overrides = {});
/// The same from a scene's text (JSON errors as file:line:col), for callers that hold it.
SceneDocument parse_scene_document(const std::string& text, const std::string& file,
                                   const std::vector<std::string>& overrides = {});

/// read_scene_document's scene.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});
Scene parse_scene(const nlohmann::json& json, const std::string& file);
/// parse_scene_document's scene.
Scene parse_scene_text(const std::string& text, const std::string& file,
                       const std::vector<std::string>& overrides = {});

}  // namespace splat
