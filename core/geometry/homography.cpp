#include "core/geometry/homography.hpp"

#include <sstream>

#include <fmt/format.h>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "core/base/error.hpp"

namespace splat {

namespace {

// |det H| relative to the scale of H: below this the map collapses the plane to a line.
bool is_singular(const Mat3& h) {
  double scale = h.cwiseAbs().maxCoeff();
  if (!(scale > 0) || !h.allFinite()) return true;
  return std::abs((h / scale).determinant()) < 1e-12;
}

}  // namespace

Homography::Homography(const Mat3& h) : m_h(h) {}

Homography Homography::parse(const std::string& text, const std::string& where) {
  std::string s = text;
  for (char& c : s)
    if (c == ',') c = ' ';
  std::istringstream in(s);
  std::vector<double> v;
  std::string tok;
  while (in >> tok) {
    try {
      size_t used = 0;
      v.push_back(std::stod(tok, &used));
      if (used != tok.size()) throw std::invalid_argument(tok);
    } catch (const std::exception&) {
      usage_error(where, "'{}' is not a number", tok);
    }
  }
  return of_values(v, where);
}

Homography Homography::of_values(const std::vector<double>& v, const std::string& where) {
  if (v.size() != 9) usage_error(where, "a homography takes 9 numbers, got {}", v.size());
  Mat3 h;
  h << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
  if (!h.allFinite()) usage_error(where, "homography has non-finite entries");
  if (is_singular(h)) usage_error(where, "homography is singular (it maps the plane onto a line or a point)");
  return Homography(h);
}

Homography Homography::fit(const std::array<Vec2, 4>& from, const std::array<Vec2, 4>& to,
                           const std::string& where) {
  // Each pair gives two rows of A h = 0 for h = (h11 .. h33) (direct linear transform).
  Eigen::Matrix<double, 8, 9> a;
  for (int i = 0; i < 4; ++i) {
    const double x = from[i].x(), y = from[i].y(), u = to[i].x(), v = to[i].y();
    a.row(2 * i) << x, y, 1, 0, 0, 0, -u * x, -u * y, -u;
    a.row(2 * i + 1) << 0, 0, 0, x, y, 1, -v * x, -v * y, -v;
  }
  Eigen::JacobiSVD<Eigen::Matrix<double, 8, 9>> svd(a, Eigen::ComputeFullV);
  const auto& sv = svd.singularValues();
  if (sv(7) < 1e-10 * sv(0))
    usage_error(where,
                "the four point pairs do not determine a homography "
                "(three points are collinear or two coincide)");
  Eigen::Matrix<double, 9, 1> h = svd.matrixV().col(8);
  Mat3 m;
  m << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  if (std::abs(m(2, 2)) > 1e-12 * m.cwiseAbs().maxCoeff()) m /= m(2, 2);
  if (is_singular(m)) usage_error(where, "the four point pairs give a singular homography");
  return Homography(m);
}

Mat2 Homography::jacobian(const Mapped& p) const {
  return jacobian_at(p.u, 1.0 / p.w);
}

Homography Homography::inverse() const {
  Mat3 inv = m_h.inverse();
  if (std::abs(inv(2, 2)) > 1e-12 * inv.cwiseAbs().maxCoeff()) inv /= inv(2, 2);
  return Homography(inv);
}

std::string Homography::to_string() const {
  return fmt::format("Homography({:.9g} {:.9g} {:.9g} {:.9g} {:.9g} {:.9g} {:.9g} {:.9g} {:.9g})", m_h(0, 0),
                     m_h(0, 1), m_h(0, 2), m_h(1, 0), m_h(1, 1), m_h(1, 2), m_h(2, 0), m_h(2, 1), m_h(2, 2));
}

}  // namespace splat
