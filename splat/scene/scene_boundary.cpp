#include "splat/scene/scene_boundary.hpp"

#include <cmath>

#include "core/base/error.hpp"
#include "core/measure/boundary.hpp"
#include "core/measure/distance.hpp"
#include "splat/scene/scene_objects.hpp"

namespace splat {

std::vector<float> depth_boundary_distance(const std::vector<float>& depth, int w, int h) {
  std::vector<uint8_t> covered(depth.size());
  for (size_t i = 0; i < covered.size(); ++i) covered[i] = std::isfinite(depth[i]);
  return distance_transform(boundary_pixels(covered, depth, w, h), w, h);
}

std::vector<float> scene_boundary_distance(const Scene& scene, int w, int h, const std::string& where) {
  if (scene.camera.width != w || scene.camera.height != h)
    input_error(where, "camera is {}x{} but the images are {}x{} (use --set camera.width=...)",
                scene.camera.width, scene.camera.height, w, h);
  const PreparedScene prepared(scene, "", "");
  return depth_boundary_distance(prepared.gbuffer.depth, w, h);
}

std::vector<float> alpha_boundary_distance(const Image& image) {
  const int w = image.width(), h = image.height();
  std::vector<uint8_t> covered(image.pixel_count());
  for (size_t i = 0; i < covered.size(); ++i) covered[i] = image.data()[i].a > 0.5f;
  return distance_transform(boundary_pixels(covered, std::vector<float>(covered.size(), 1.0f), w, h), w, h);
}

}  // namespace splat
