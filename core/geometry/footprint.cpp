#include "core/geometry/footprint.hpp"

#include <algorithm>
#include <cmath>

#include "core/base/error.hpp"

namespace splat {

FootprintRule parse_footprint_rule(const std::string& name, const std::string& where) {
  if (name == "rows") return FootprintRule::rows;
  if (name == "columns") return FootprintRule::columns;
  usage_error(where, "unknown footprint rule '{}' (valid: rows, columns)", name);
}

AxisFootprint axis_footprint(const Mat2& j, FootprintRule rule) {
  AxisFootprint f;
  if (rule == FootprintRule::rows) {
    f.sigma_s = std::abs(j(0, 0)) + std::abs(j(0, 1));
    f.sigma_t = std::abs(j(1, 0)) + std::abs(j(1, 1));
  } else {
    f.sigma_s = std::abs(j(0, 0)) + std::abs(j(1, 0));
    f.sigma_t = std::abs(j(0, 1)) + std::abs(j(1, 1));
  }
  f.sigma_s = std::max(f.sigma_s, 1.0);
  f.sigma_t = std::max(f.sigma_t, 1.0);
  return f;
}

PrincipalFootprint principal_footprint(const Mat2& j) {
  const Mat2 m = j * j.transpose();
  const double a = m(0, 0), b = m(0, 1), c = m(1, 1);
  const double mean = 0.5 * (a + c);
  const double d = std::sqrt(std::max(0.0, 0.25 * (a - c) * (a - c) + b * b));
  PrincipalFootprint f;
  f.s1 = std::sqrt(std::max(0.0, mean + d));
  f.s2 = std::sqrt(std::max(0.0, mean - d));
  // e1: the eigenvector of s1^2 (the angle 0.5 atan2(2b, a - c), without the trigonometry),
  // from whichever row of J J^T - s1^2 I is the larger, with e1.x >= 0 as atan2 would give.
  const double l = mean + d;
  Vec2 v = a >= c ? Vec2(l - c, b) : Vec2(b, l - a);
  const double norm = v.norm();
  v = norm > 0 ? Vec2(v / norm) : Vec2(1, 0);
  if (v.x() < 0 || (v.x() == 0 && v.y() < 0)) v = -v;
  f.e1 = v;
  f.e2 = Vec2(-f.e1.y(), f.e1.x());
  return f;
}

// The part of clamp_footprint past its test of s1: J's axes, and its scales clamped.
Mat2 clamp_footprint_past(const Mat2& j, double max_extent, bool* clamped) {
  const PrincipalFootprint p = principal_footprint(j);
  if (clamped) *clamped = p.s1 > max_extent;
  if (!(p.s1 > max_extent)) return j;
  // J = U S V^T, so U diag(c_i / s_i) U^T J = U diag(c_i) V^T.
  const double c1 = max_extent / p.s1, c2 = p.s2 > max_extent ? max_extent / p.s2 : 1.0;
  const Mat2 scale = c1 * p.e1 * p.e1.transpose() + c2 * p.e2 * p.e2.transpose();
  return scale * j;
}

}  // namespace splat
