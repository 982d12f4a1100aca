#pragma once
/// The point of a face seen at perspective-correct barycentrics lambda: its world position and
/// its interpolated shading normal, turned towards the viewer (two-sided shading, shading.hpp),
/// and its interpolated vertex colour (white where the mesh has none), which the texture's colour
/// is multiplied by (glTF's COLOR_0 rule; vertex_colored).

#include "core/geometry/linalg.hpp"
#include "mesh/data/triangle_mesh.hpp"

namespace splat {

struct SurfacePoint {
  Vec3 position, normal, to_viewer;
  Vec3 color{1, 1, 1};
};

inline SurfacePoint surface_point(const TriangleMesh& mesh, int face, const Vec3& lambda, const Vec3& eye) {
  SurfacePoint s{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  for (int k = 0; k < 3; ++k) {
    s.normal += lambda[k] * mesh.normals[face][k];
    s.position += lambda[k] * mesh.corner(face, k);
  }
  s.normal = s.normal.norm() > 0 ? Vec3(s.normal.normalized()) : Vec3(0, 1, 0);
  s.to_viewer = (eye - s.position).normalized();
  if (s.normal.dot(s.to_viewer) < 0) s.normal = -s.normal;
  if (mesh.has_colors())
    s.color = lambda[0] * mesh.colors[face][0] + lambda[1] * mesh.colors[face][1] +
              lambda[2] * mesh.colors[face][2];
  return s;
}

/// The texture's colour times the vertex colour (alpha as it is).
inline Rgba vertex_colored(const Rgba& c, const Vec3& color) {
  return {c.r * static_cast<float>(color.x()), c.g * static_cast<float>(color.y()),
          c.b * static_cast<float>(color.z()), c.a};
}

}  // namespace splat
