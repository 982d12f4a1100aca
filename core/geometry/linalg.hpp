#pragma once
/// Small fixed-size vector and matrix types (Eigen) used throughout.
/// Texture space u = (s, t) is in texel units; screen space x = (x, y) in pixel units, y down.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <string>

#include <fmt/format.h>

namespace splat {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec3f = Eigen::Vector3f;  ///< per-pixel normals: half the memory of Vec3
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;

inline std::string to_string(const Mat2& m) {
  return fmt::format("[[{:.6g}, {:.6g}], [{:.6g}, {:.6g}]]", m(0, 0), m(0, 1), m(1, 0), m(1, 1));
}
inline std::string to_string(const Vec2& v) {
  return fmt::format("({:.6g}, {:.6g})", v.x(), v.y());
}

}  // namespace splat
