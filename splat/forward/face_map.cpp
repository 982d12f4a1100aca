// The exact map of a face from the screen to its texels (Eq. 1), and its image on screen.

#include <algorithm>
#include <cmath>

#include "splat/forward/surface_samples.hpp"

namespace splat {

bool face_map(const Camera& camera, const Vec3 (&p)[3], const Vec2 (&u)[3], FaceMap& map) {
  Mat3 m, uv;
  for (int c = 0; c < 3; ++c) {
    m.col(c) = camera.k() * camera.to_camera(p[c]);
    uv.col(c) = Vec3(u[c].x(), u[c].y(), 1);
  }
  if (!(std::abs((m / m.cwiseAbs().maxCoeff()).determinant()) > 1e-14)) return false;
  map.to_texture = uv * m.inverse();
  if (!(std::abs((uv / uv.cwiseAbs().maxCoeff()).determinant()) > 1e-14)) return false;
  map.to_screen = map.to_texture.inverse();
  map.has_depth = true;
  map.near = camera.spec().near;
  // The face's image (FaceMap::edge), where it lies in front.
  bool in_front = true;
  Vec2 q[3];
  for (int c = 0; c < 3; ++c) {
    const Vec3& h = m.col(c);
    q[c] = Vec2(h.x() / h.z(), h.y() / h.z());
    in_front &= h.z() >= map.near && q[c].allFinite();
  }
  const double twice_area = (q[1] - q[0]).x() * (q[2] - q[0]).y() - (q[1] - q[0]).y() * (q[2] - q[0]).x();
  if (in_front && twice_area != 0) {
    map.has_image = true;
    map.x0 = std::min({q[0].x(), q[1].x(), q[2].x()}), map.x1 = std::max({q[0].x(), q[1].x(), q[2].x()});
    map.y0 = std::min({q[0].y(), q[1].y(), q[2].y()}), map.y1 = std::max({q[0].y(), q[1].y(), q[2].y()});
    for (int e = 0; e < 3; ++e) {
      const Vec2 a = q[e], b = q[(e + 1) % 3], d = b - a;
      // inside: the side of the third corner, (d x (x - a)) sign(area) >= 0, as a unit normal
      const double sign = twice_area > 0 ? 1 : -1, len = d.norm();
      const double na = -d.y() * sign / len, nb = d.x() * sign / len;
      map.edge[e][0] = na, map.edge[e][1] = nb, map.edge[e][2] = -(na * a.x() + nb * a.y());
    }
  }
  return map.to_texture.allFinite() && map.to_screen.allFinite();
}

}  // namespace splat
