#pragma once
/// A planar homography, paper Eq. 1: u = H x in homogeneous coordinates, mapping a destination
/// (output) pixel position x to a source (input) position u, both continuous with pixel centers
/// at +1/2 and y down.

#include <array>
#include <string>
#include <vector>

#include "core/geometry/linalg.hpp"

namespace splat {

class Homography {
 public:
  explicit Homography(const Mat3& h = Mat3::Identity());

  /// "h11 h12 h13 h21 h22 h23 h31 h32 h33" (spaces or commas); a singular matrix is an error.
  static Homography parse(const std::string& text, const std::string& where);
  /// The 9 values h11 .. h33, row by row; non-finite or singular is an error.
  static Homography of_values(const std::vector<double>& values, const std::string& where);
  /// The homography taking each `from[i]` to `to[i]` (8x8 linear solve, h33 = 1 unless that is
  /// degenerate, then the null space of the full 8x9 system).
  static Homography fit(const std::array<Vec2, 4>& from, const std::array<Vec2, 4>& to,
                        const std::string& where);

  struct Mapped {
    Vec2 u;
    double w;  ///< the homogeneous divisor; w <= 0 means x lies on or beyond the horizon
  };
  Mapped map(const Vec2& x) const {
    const Vec3 p = m_h * Vec3(x.x(), x.y(), 1.0);
    return {Vec2(p.x() / p.z(), p.y() / p.z()), p.z()};
  }

  /// Eq. 2, analytic: with w = h31 x + h32 y + h33 and (s, t) = map(x),
  /// J11 = (h11 - s h31)/w, J12 = (h12 - s h32)/w, J21 = (h21 - t h31)/w, J22 = (h22 - t h32)/w.
  Mat2 jacobian(const Vec2& x) const { return jacobian(map(x)); }
  /// The same from an already mapped point (saves mapping x twice on the per-pixel path).
  Mat2 jacobian(const Mapped& mapped) const;

  /// map(x) and its Jacobian with one division: u and J times 1 / w, within an ulp or two of
  /// the quotients. The backward renderers' per-pixel path, where six divisions in double were
  /// a tenth of a lookup's time.
  Mapped map_with_jacobian(const Vec2& x, Mat2& j) const {
    const Vec3 p = m_h * Vec3(x.x(), x.y(), 1.0);
    const double r = 1.0 / p.z();
    const Vec2 u(p.x() * r, p.y() * r);
    j = jacobian_at(u, r);
    return {u, p.z()};
  }

  Homography inverse() const;
  const Mat3& matrix() const { return m_h; }
  std::string to_string() const;

 private:
  /// Eq. 2 at u = map(x), with r = 1 / w.
  Mat2 jacobian_at(const Vec2& u, double r) const {
    Mat2 j;
    j << (m_h(0, 0) - u.x() * m_h(2, 0)) * r, (m_h(0, 1) - u.x() * m_h(2, 1)) * r,  //
        (m_h(1, 0) - u.y() * m_h(2, 0)) * r, (m_h(1, 1) - u.y() * m_h(2, 1)) * r;
    return j;
  }

  Mat3 m_h;
};

}  // namespace splat
