#pragma once
/// The objects of a scene made ready to render: the mesh (loaded or built, transformed to world
/// space, with its UVs) and the texture (loaded or procedural, with its addressing). Shared by
/// the backward and (later) the forward renderer.

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/filters/filter.hpp"
#include "mesh/camera/camera.hpp"
#include "mesh/data/connectivity.hpp"
#include "mesh/data/triangle_mesh.hpp"
#include "mesh/io/point_cloud.hpp"
#include "mesh/lod/surfel_tree.hpp"
#include "mesh/raster/raster.hpp"
#include "splat/scene/scene.hpp"

namespace splat {

struct SceneObject {
  TriangleMesh mesh;              ///< empty for a cloud
  MeshConnectivity connectivity;  ///< the mesh's, for the forward sampler
  MeshReport report;
  Texture texture;  ///< none for a cloud
  std::string where;
  /// A points object (docs/points.md): the surfels in world space, and what their file held.
  bool is_points = false;
  PointCloud cloud;
  PointCloudReport cloud_report;
  SurfelTree tree;  ///< the cloud's level of detail
};

std::vector<SceneObject> build_objects(const Scene& scene);

/// What both mappings start from: the camera, the filter SPEC in force (the override if given,
/// else the scene's render.filter), the objects, and the depth pass (the meshes' raster, with
/// point clouds' nearest discs in its depths), with their times. With a `frame` (a window of
/// the image), the depth pass holds that frame's pixels alone (rasterize, raster.hpp), and the
/// memory a render may take is counted for the frame's pixels.
struct PreparedScene {
  PreparedScene(const Scene& scene, const std::string& filter_override, const std::string& override_where,
                int threads = 0, const PixelWindow& frame = {});

  Camera camera;
  PixelWindow frame;  ///< the pixels rendered: a window, or the whole image
  std::string filter_spec, filter_where;
  std::unique_ptr<Filter> filter;  ///< made first, so a bad SPEC fails before anything loads
  double setup_seconds = 0;        ///< making the objects (0 where a render before made them); before them
  /// Shared with the renders before and after it of the same scene's objects (object_cache.hpp).
  std::shared_ptr<const std::vector<SceneObject>> shared;
  const std::vector<SceneObject>& objects;
  std::vector<const TriangleMesh*> meshes;  ///< into objects
  RasterStats raster_stats;
  GBuffer gbuffer;
  double raster_seconds = 0;
};

/// Each object's cloud, null where it is a mesh: for rasterize_clouds.
std::vector<const PointCloud*> object_clouds(const std::vector<SceneObject>& objects);

/// A usage error at the first points object of the scene, for a renderer that draws meshes only
/// (backward mapping): `what` names the renderer.
void require_meshes_only(const Scene& scene, const std::string& what);

/// The part of an object's stats both mappings report: where it came from, its mesh, what
/// validation dropped, its texture.
nlohmann::json object_stats(const SceneObject& object);

}  // namespace splat
