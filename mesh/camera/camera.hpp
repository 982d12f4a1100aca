#pragma once
/// A look-at pinhole camera. Camera space: x right, y up, looking down -z; the depth of a point
/// is d = -z. Screen: pixel units, y down, x = cx + f X / d, y = cy - f Y / d with
/// f = (height / 2) / tan(fov_y / 2) and (cx, cy) the image center. In homogeneous form
/// (x d, y d, d) = K P for camera-space P, with K below, so a plane maps by a homography.

#include <limits>
#include <string>

#include "core/geometry/linalg.hpp"
#include "core/geometry/pixel_window.hpp"

namespace splat {

/// The largest side of a camera's image: a gigapixel frame (32768^2) renders by windows, each
/// holding its own pixels. The splatter keeps a row's columns in 16 bits (SplatRows).
constexpr int kMaxImageSide = 32768;

struct CameraSpec {
  Vec3 eye{0, 0.4, 2.2}, target{0, 0.1, 0}, up{0, 1, 0};
  double fov_y_deg = 40;
  int width = 512, height = 512;
  double near = 0.01;
  /// Intrinsics in pixels (a capture's, a calibration's): the focal lengths along x and y (0:
  /// from fov_y_deg and the height; one given, the other the same) and the principal point,
  /// pixel-edge coordinates from the top left (NaN: the image's centre). x = cx + fx X / d,
  /// y = cy - fy Y / d.
  double fx = 0, fy = 0;
  double cx = std::numeric_limits<double>::quiet_NaN(), cy = std::numeric_limits<double>::quiet_NaN();
};

class Camera {
 public:
  /// Checks the spec (eye != target, up not parallel to the view, 0 < fov < 180, near > 0);
  /// errors name `where`.
  Camera(const CameraSpec& spec, const std::string& where);

  const CameraSpec& spec() const { return m_spec; }
  int width() const { return m_spec.width; }
  int height() const { return m_spec.height; }
  /// The focal length along y (pixels), and along x.
  double focal() const { return m_focal; }
  double focal_x() const { return m_focal_x; }
  /// The principal point (pixel-edge coordinates).
  double cx() const { return -m_k(0, 2); }
  double cy() const { return -m_k(1, 2); }

  Vec3 to_camera(const Vec3& world) const { return m_rotation * (world - m_spec.eye); }
  /// Homogeneous screen coordinates (x d, y d, d) of a camera-space point.
  Vec3 homogeneous(const Vec3& camera_point) const { return m_k * camera_point; }
  /// D pi: the 2x3 Jacobian of the screen position with respect to the world position.
  Eigen::Matrix<double, 2, 3> projection_jacobian(const Vec3& world) const {
    return projection_jacobian_at(to_camera(world));
  }
  /// The same at a point given in camera space (to_camera(world)), for a caller that has it.
  /// Inline: the forward's sampling takes it for every sample.
  Eigen::Matrix<double, 2, 3> projection_jacobian_at(const Vec3& camera_point) const {
    const double d = -camera_point.z();
    // x = cx + f X / d, y = cy - f Y / d, d = -Z: derivatives in camera space, then by rotation.
    Eigen::Matrix<double, 2, 3> j;
    j << m_focal_x / d, 0, m_focal_x * camera_point.x() / (d * d), 0, -m_focal / d,
        -m_focal * camera_point.y() / (d * d);
    return j * m_rotation;
  }
  const Mat3& k() const { return m_k; }
  /// World to camera space's rotation (rows: right, up, back).
  const Mat3& rotation() const { return m_rotation; }
  /// The same camera with its image moved by `offset` pixels: pixel center (x + 1/2, y + 1/2) of
  /// the result sees what position (x + 1/2 + offset.x, y + 1/2 + offset.y) of this one sees.
  /// The reference's stratified passes (docs/design.md section 7) rasterize through these.
  Camera shifted(const Vec2& offset) const;
  /// `w`, or the whole image where `w` is empty.
  PixelWindow window_or_whole(const PixelWindow& w) const {
    return w.empty() ? PixelWindow{0, 0, width(), height()} : w;
  }

 private:
  CameraSpec m_spec;
  Mat3 m_rotation;  ///< world -> camera
  Mat3 m_k;
  double m_focal, m_focal_x;
};

}  // namespace splat
