/// `splat points SCENE.json -o OUT.ply`: a scene object's mesh sampled into a surfel cloud, one
/// surfel a vertex with its normal, a radius from the spacing and its texture's color
/// (scene_points.hpp); the cloud is in the scene's world coordinates. `--gaussians` writes each
/// surfel as a flat Gaussian instead (gaussian_cloud.hpp): a Gaussian scene with a ground truth.

#include <iostream>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "mesh/io/gaussian_cloud.hpp"
#include "splat/app/commands.hpp"
#include "splat/scene/scene_points.hpp"

namespace splat {

namespace {

struct PointsOptions {
  std::string scene, output;
  std::vector<std::string> sets;
  int object = 0;
  bool gaussians = false;
};

int run_points(const PointsOptions& o) {
  if (o.output.size() < 4 || o.output.substr(o.output.size() - 4) != ".ply")
    usage_error("-o", "the cloud is written as PLY: '{}' does not end in .ply", o.output);
  const Scene scene = load_scene(o.scene, o.sets);
  const std::vector<SceneObject> objects = build_objects(scene);
  if (o.object < 0 || o.object >= static_cast<int>(objects.size()))
    usage_error("--object", "{} has {} object(s): {} is not one", o.scene, objects.size(), o.object);
  const PointCloud cloud = surfels_from_object(objects[o.object]);
  if (o.gaussians)
    write_gaussians_ply(o.output, gaussians_from_surfels(cloud));
  else
    write_point_cloud_ply(o.output, cloud);
  double mean = 0;
  for (double r : cloud.radius) mean += r / static_cast<double>(cloud.size());
  std::cerr << fmt::format("points: {} {} from object {} of {}, mean radius {:.4g}: {}\n", cloud.size(),
                           o.gaussians ? "flat Gaussians" : "surfels", o.object, o.scene, mean, o.output);
  return 0;
}

}  // namespace

Command add_points_command(CLI::App& app) {
  auto o = std::make_shared<PointsOptions>();
  CLI::App* sub = app.add_subcommand("points", "sample a scene object's mesh into a surfel cloud (PLY)");
  sub->add_option("scene", o->scene, "scene file (JSON)")->required();
  sub->add_option("-o,--output", o->output, "the cloud, a binary PLY")->required();
  sub->add_option("--object", o->object, "which object of the scene (default 0)");
  sub->add_option("--set", o->sets, "override a scene value, e.g. objects.0.texture.size=[512,512]");
  sub->add_flag("--gaussians", o->gaussians,
                "write flat Gaussians (a 3DGS PLY, one a surfel, opacity 0.99, degree 0) instead of surfels");
  return [o] { return run_points(*o); };
}

const CommandRegistration registered_points{90, add_points_command};

}  // namespace splat
