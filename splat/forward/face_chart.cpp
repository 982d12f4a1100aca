#include "splat/forward/face_chart.hpp"

#include <algorithm>
#include <cmath>

#include "splat/scene/surface_point.hpp"

namespace splat::sampling {

bool turned_away(const Camera& camera, const Vec3 (&p)[3], bool inside_out) {
  const Vec3 n = (p[1] - p[0]).cross(p[2] - p[0]) * (inside_out ? -1.0 : 1.0);
  const Vec3& eye = camera.spec().eye;
  double reach = eye.norm();
  for (const Vec3& c : p) reach = std::max(reach, c.norm());
  const double margin = 1e-9 * n.norm() * reach;
  for (const Vec3& c : p)
    if (!(n.dot(eye - c) < -margin)) return false;
  return true;
}

bool sees_back(const Camera& camera, const Vec3 (&p)[3], bool flipped) {
  // Within about 3 degrees of edge-on a face counts as a front: a silhouette's pixel may see such
  // a face from behind, whose own splats are too few to cover it, where the front's reach it.
  constexpr double kEdgeOn = 0.05;  // the cosine of the angle to the line of sight
  const Vec3 n = (p[1] - p[0]).cross(p[2] - p[0]) * (flipped ? -1.0 : 1.0);
  const Vec3 e = camera.spec().eye - (p[0] + p[1] + p[2]) / 3;
  return n.dot(e) < -kEdgeOn * n.norm() * e.norm();
}

bool own_chart(const Texture& texture) {
  return texture.is_uniform() && !texture.address().any(Address::border);
}

bool repeats(const Texture& texture) {
  auto r = [](Address a) { return a == Address::wrap || a == Address::mirror; };
  return r(texture.address().s) && r(texture.address().t);
}

OwnChart own_chart_of(const TriangleMesh& mesh, const Camera& camera, size_t f) {
  const Vec3 p[3] = {mesh.corner(f, 0), mesh.corner(f, 1), mesh.corner(f, 2)};
  const Vec3 n = (p[1] - p[0]).cross(p[2] - p[0]).cwiseAbs();
  const int drop = n.x() >= n.y() && n.x() >= n.z() ? 0 : n.y() >= n.z() ? 1 : 2;
  OwnChart c;
  c.a = drop == 0 ? 1 : 0, c.b = drop == 2 ? 1 : 2;
  // T = dp/dw for the unscaled chart w = (p_a, p_b), then each corner's pixels a world unit
  // along the two axes, |D pi T e|.
  Mat2 dw;
  dw << p[1][c.a] - p[0][c.a], p[2][c.a] - p[0][c.a], p[1][c.b] - p[0][c.b], p[2][c.b] - p[0][c.b];
  if (!(std::abs(dw.determinant()) > 0)) return c;
  Eigen::Matrix<double, 3, 2> dp;
  dp << p[1] - p[0], p[2] - p[0];
  const Eigen::Matrix<double, 3, 2> t = dp * dw.inverse();
  Vec2 most(0, 0), least(1e300, 1e300);
  bool in_view = true;
  for (const Vec3& q : p) {
    const Vec3 pc = camera.to_camera(q);
    if (!(-pc.z() > camera.spec().near)) return c;
    // Rows of a face's whole chart: only for faces within the view, grown by a margin (a face
    // running far past it, beside the camera say, is walked, and its squares off screen culled).
    const Vec3 h = camera.k() * pc;
    const double x = h.x() / h.z(), y = h.y() / h.z(), margin = 64;
    in_view &= x > -margin && y > -margin && x < camera.width() + margin && y < camera.height() + margin;
    const Eigen::Matrix<double, 2, 2> a = camera.projection_jacobian_at(pc) * t;
    const Vec2 px(a.col(0).norm(), a.col(1).norm());
    most = most.cwiseMax(px), least = least.cwiseMin(px);
  }
  if (!(least.x() > 0 && least.y() > 0) || !most.allFinite()) return c;
  // The power of two nearest the geometric mean of the corners' pixels a unit: within a
  // factor 2 of each corner's where they vary by at most 2 times (2^0.5 from the rounding).
  c.scale = Vec2(std::exp2(std::clamp(std::round(0.5 * std::log2(most.x() * least.x())), -60.0, 60.0)),
                 std::exp2(std::clamp(std::round(0.5 * std::log2(most.y() * least.y())), -60.0, 60.0)));
  c.scaled = true;
  c.single = most.x() <= 2 * least.x() && most.y() <= 2 * least.y();
  c.in_view = c.single && in_view;
  Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const Vec3& q : p) {
    const Vec2 u = Vec2(q[c.a], q[c.b]).cwiseProduct(c.scale);
    lo = lo.cwiseMin(u), hi = hi.cwiseMax(u);
  }
  c.extent =
      static_cast<int>(std::clamp(std::ceil(std::log2(std::max((hi - lo).maxCoeff(), 1.0))) + 1, 0.0, 30.0));
  return c;
}

OwnChart face_chart(const SceneObject& object, const Camera& camera, size_t f, Vec2 (&u)[3],
                    Eigen::Matrix<double, 3, 2>* tangent) {
  const TriangleMesh& mesh = object.mesh;
  const int tw = object.texture.width(), th = object.texture.height();
  if (!own_chart(object.texture)) {
    for (int c = 0; c < 3; ++c) u[c] = uv_to_texel(mesh.uvs[f][c], tw, th);
    if (tangent) *tangent = tangent_frame(mesh, f, tw, th);
    return {};
  }
  const OwnChart chart = own_chart_of(mesh, camera, f);
  const Vec3 p[3] = {mesh.corner(f, 0), mesh.corner(f, 1), mesh.corner(f, 2)};
  for (int c = 0; c < 3; ++c) u[c] = Vec2(p[c][chart.a], p[c][chart.b]).cwiseProduct(chart.scale);
  if (!tangent) return chart;
  // p(u) = p0 + T (u - u0): T [u1 - u0, u2 - u0] = [p1 - p0, p2 - p0]; zero where degenerate.
  Mat2 du;
  du << u[1] - u[0], u[2] - u[0];
  Eigen::Matrix<double, 3, 2> dp;
  dp << p[1] - p[0], p[2] - p[0];
  *tangent = std::abs(du.determinant()) > 1e-300 ? Eigen::Matrix<double, 3, 2>(dp * du.inverse())
                                                 : Eigen::Matrix<double, 3, 2>::Zero();
  return chart;
}

}  // namespace splat::sampling
