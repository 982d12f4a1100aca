#pragma once
/// The point of a face seen at perspective-correct barycentrics lambda: its world position and
/// its interpolated shading normal, turned towards the viewer (two-sided shading, shading.hpp).

#include "core/linalg.hpp"
#include "mesh/triangle_mesh.hpp"

namespace splat {

struct SurfacePoint {
  Vec3 position, normal, to_viewer;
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
  return s;
}

}  // namespace splat
