#include "splat/scene/scene_points.hpp"

#include <array>
#include <cmath>
#include <map>

#include "core/filters/filter_registry.hpp"
#include "core/filters/kernel_filter.hpp"
#include "core/filters/kernel_jsinc.hpp"

namespace splat {

PointCloud surfels_from_object(const SceneObject& object) {
  const TriangleMesh& mesh = object.mesh;
  const Texture& texture = object.texture;
  const size_t n = mesh.positions.size();
  // Per vertex: the faces' area-weighted normal, one UV (the first face's: at a seam either
  // side's texel is the same surface), and the areas of its faces in the world and in texels.
  std::vector<Vec3> normal(n, Vec3::Zero());
  std::vector<Vec2> uv(n, Vec2::Zero());
  std::vector<double> world_area(n, 0), texel_area(n, 0);
  std::vector<char> used(n, 0);
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    const Vec3 cross = (mesh.corner(f, 1) - mesh.corner(f, 0)).cross(mesh.corner(f, 2) - mesh.corner(f, 0));
    Vec2 t[3];
    for (int k = 0; k < 3; ++k)
      t[k] = mesh.has_uvs() ? uv_to_texel(mesh.uvs[f][k], texture.width(), texture.height()) : Vec2(0, 0);
    const Vec2 e1 = t[1] - t[0], e2 = t[2] - t[0];
    const double uv_area = 0.5 * std::abs(e1.x() * e2.y() - e1.y() * e2.x());
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.faces[f][k];
      normal[v] += cross;
      world_area[v] += 0.5 * cross.norm(), texel_area[v] += uv_area;
      if (!used[v]) uv[v] = t[k];
      used[v] = 1;
    }
  }
  // A seam or a pole repeats a position under several vertices (a sphere's pole, 64 times): one
  // surfel for each position, the first vertex's UV, the normals of all its faces.
  std::map<std::array<double, 3>, size_t> first;
  std::vector<size_t> kept;
  for (size_t v = 0; v < n; ++v) {
    if (!used[v]) continue;
    const Vec3& p = mesh.positions[v];
    const auto [it, fresh] = first.try_emplace({p.x(), p.y(), p.z()}, v);
    if (fresh) {
      kept.push_back(v);
    } else {
      normal[it->second] += normal[v];
      world_area[it->second] += world_area[v], texel_area[it->second] += texel_area[v];
    }
  }
  PointCloud cloud;
  std::vector<size_t> source;  // the vertex of each surfel
  for (size_t v : kept)
    if (normal[v].norm() > 0) {
      cloud.position.push_back(mesh.positions[v]);
      cloud.normal.push_back(normal[v].normalized());
      source.push_back(v);
    }
  cloud.radius = estimate_radii(cloud.position);
  // The color: jsinc over the disc, J = (disc diameter in texels) I.
  const auto filter = make_filter("jsinc", "points");
  filter->prepare(texture);
  const auto& jsinc = dynamic_cast<const KernelFilter<JsincKernel>&>(*filter);
  GatherScratch scratch;
  FilterStats stats;
  for (size_t i = 0; i < source.size(); ++i) {
    const size_t v = source[i];
    const double texels_per_unit = world_area[v] > 0 ? std::sqrt(texel_area[v] / world_area[v]) : 0;
    const double footprint = std::max(1.0, 2 * cloud.radius[i] * texels_per_unit);
    const Rgba c = jsinc.filter_one(texture, uv[v], footprint * Mat2::Identity(), scratch, stats);
    cloud.color.emplace_back(std::max(c.r, 0.0f), std::max(c.g, 0.0f), std::max(c.b, 0.0f));
  }
  return cloud;
}

}  // namespace splat
