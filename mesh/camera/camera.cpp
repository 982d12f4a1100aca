#include "mesh/camera/camera.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "core/base/error.hpp"

namespace splat {

Camera::Camera(const CameraSpec& spec, const std::string& where) : m_spec(spec) {
  const Vec3 forward = spec.target - spec.eye;
  if (!(forward.norm() > 1e-12)) input_error(where, "camera eye and target coincide");
  const Vec3 back = -forward.normalized();
  const Vec3 right = spec.up.cross(back);
  if (!(right.norm() > 1e-9 * spec.up.norm()) || !(spec.up.norm() > 0))
    input_error(where, "camera up is parallel to the view direction (or zero)");
  if (!(spec.fov_y_deg > 0 && spec.fov_y_deg < 180))
    input_error(where, "camera fov_y_deg must be in (0, 180)");
  if (!(spec.near > 0)) input_error(where, "camera near must be positive");
  if (spec.width < 1 || spec.height < 1 || spec.width > kMaxImageSide || spec.height > kMaxImageSide)
    input_error(where, "camera size {}x{} is outside 1x1 .. {}x{}", spec.width, spec.height, kMaxImageSide,
                kMaxImageSide);
  const Vec3 r = right.normalized(), u = back.cross(r);
  m_rotation.row(0) = r;
  m_rotation.row(1) = u;
  m_rotation.row(2) = back;
  for (const double f : {spec.fx, spec.fy})
    if (!(f >= 0) || !std::isfinite(f)) input_error(where, "camera fx and fy must be positive pixels");
  for (const double c : {spec.cx, spec.cy})
    if (std::isinf(c)) input_error(where, "camera cx and cy must be finite pixels");
  m_focal = spec.fy > 0   ? spec.fy
            : spec.fx > 0 ? spec.fx
                          : 0.5 * spec.height / std::tan(0.5 * spec.fov_y_deg * M_PI / 180);
  m_focal_x = spec.fx > 0 ? spec.fx : m_focal;
  const double cx = std::isnan(spec.cx) ? 0.5 * spec.width : spec.cx,
               cy = std::isnan(spec.cy) ? 0.5 * spec.height : spec.cy;
  // (x d, y d, d) with d = -Z: fx X + cx d, -fy Y + cy d, d.
  m_k << m_focal_x, 0, -cx, 0, -m_focal, -cy, 0, 0, -1;
}

Camera Camera::shifted(const Vec2& offset) const {
  Camera c = *this;
  // x = cx + f X / d: the principal point moves by -offset (K holds -cx, -cy).
  c.m_k(0, 2) += offset.x();
  c.m_k(1, 2) += offset.y();
  return c;
}

}  // namespace splat
