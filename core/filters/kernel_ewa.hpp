#pragma once
/// `ewa`: the elliptical weighted average resampling filter (Greene and Heckbert 1986; Zwicker et
/// al. 2001). Gaussians of std 1/2 in pixel and in texel units (the paper's Fig. 1 Gaussian
/// exp(-2 r^2)) combined by adding covariances in texture space, V = (J J^T + I) / 4:
///   rho(du) = exp(-du^T V^-1 du / 2) / (2 pi sqrt(det V) (1 - exp(-R_g^2 / 2))),
/// cut where du^T V^-1 du > R_g^2 (default R_g = 2, as Heckbert and pbrt). The last factor is the
/// mass of a 2D Gaussian inside Mahalanobis radius R_g, so the truncated kernel integrates to 1.
/// `taper` (default) subtracts the value at the cut, as pbrt's Gaussian filter does, so the
/// kernel reaches 0 continuously; its mass is then 1 - (1 + R_g^2/2) exp(-R_g^2/2). The plain
/// cut leaves a step of exp(-R_g^2/2) = 13.5% of the peak at R_g = 2: splatted on a texel
/// lattice, the weight sum then jumps between 0.91 and 1.11 as lattice points cross the cut
/// (at J = I the diagonal neighbours sit exactly on it), which the forward weight AOV shows.
/// `max_aniso` > 0 clamps the ratio of the ellipse's axes by growing the minor one (off: 0).

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "core/filters/filter_entry.hpp"
#include "core/geometry/footprint.hpp"

namespace splat {

/// exp(-q / 2) for q in [0, R_g^2], tabulated (linear interpolation, 256 samples per unit of q).
class GaussianTable {
 public:
  explicit GaussianTable(double cutoff) : m_q_end(static_cast<float>(cutoff * cutoff)) {
    int n = static_cast<int>(std::ceil(m_q_end * kPerUnit)) + 2;
    m_table.resize(n);
    for (int i = 0; i < n; ++i) m_table[i] = static_cast<float>(std::exp(-0.5 * i / kPerUnit));
  }
  /// q below 0 reads as 0: a conic's form is never negative, but summed in float for a thin
  /// ellipse its three terms cancel to a few 1/32 below 0 near the centre (test_kernels.cpp).
  float operator()(float q) const {
    if (!(q < m_q_end)) return 0.0f;
    float x = std::max(q, 0.0f) * kPerUnit;
    int i = static_cast<int>(x);
    float f = x - static_cast<float>(i);
    return m_table[i] + f * (m_table[i + 1] - m_table[i]);
  }
  float q_end() const { return m_q_end; }

 private:
  static constexpr float kPerUnit = 256.0f;
  float m_q_end;
  std::vector<float> m_table;
};

struct EwaKernel {
  std::shared_ptr<const GaussianTable> g;
  double cutoff = 2;     ///< R_g, in standard deviations
  double max_aniso = 0;  ///< 0: no clamp
  bool taper = true;     ///< subtract the value at the cut

  struct Footprint {
    float q11, q12, q22;  ///< the conic V^-1
    float norm;
    float floor;      ///< exp(-R_g^2/2) with taper, else 0
    double v11, v22;  ///< diagonal of V, for the bounding box
    double extent;    ///< largest singular value of J (texels per pixel, widest axis)
  };
  static constexpr const char* name = "ewa";
  static constexpr bool separable = false;

  Footprint footprint(const Mat2& jacobian) const {
    Mat2 v = ewa_covariance(jacobian);
    if (max_aniso > 0) {
      // Grow the minor axis so that sqrt(lambda1 / lambda2) <= max_aniso.
      PrincipalFootprint p = principal_footprint(jacobian * jacobian.transpose() + Mat2::Identity());
      double l1 = p.s1 / 4, l2 = std::max(p.s2 / 4, l1 / (max_aniso * max_aniso));
      v = l1 * p.e1 * p.e1.transpose() + l2 * p.e2 * p.e2.transpose();
    }
    const double det = v.determinant();
    const Mat2 q = v.inverse();
    const double edge = std::exp(-0.5 * cutoff * cutoff);
    const double mass = taper ? 1 - (1 + 0.5 * cutoff * cutoff) * edge : 1 - edge;
    Footprint f;
    f.q11 = static_cast<float>(q(0, 0)), f.q12 = static_cast<float>(q(0, 1)),
    f.q22 = static_cast<float>(q(1, 1));
    f.norm = static_cast<float>(1 / (2 * M_PI * std::sqrt(det) * mass));
    f.floor = static_cast<float>(taper ? edge : 0.0);
    f.v11 = v(0, 0), f.v22 = v(1, 1);
    f.extent = principal_footprint(jacobian).s1;
    return f;
  }
  double extent(const Footprint& f) const { return f.extent; }
  /// The ellipse du^T V^-1 du = R_g^2 lies within |ds| <= R_g sqrt(V11), |dt| <= R_g sqrt(V22).
  Vec2 half_extent(const Footprint& f) const {
    return {cutoff * std::sqrt(f.v11), cutoff * std::sqrt(f.v22)};
  }
  float weight(const Footprint& f, float ds, float dt) const {
    float q = f.q11 * ds * ds + 2 * f.q12 * ds * dt + f.q22 * dt * dt;
    const float e = (*g)(q);
    return e > 0.0f ? (e - f.floor) * f.norm : 0.0f;
  }
};

/// The registry's `ewa`.
FilterEntry ewa_entry();

}  // namespace splat
