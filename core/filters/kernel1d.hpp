#pragma once
/// One-dimensional kernels, in units of their own argument.
///
/// `WindowedSinc` is k(x) = sinc(x) w(x / R) for |x| < R, scaled so that its integral is 1
/// (docs/design.md section 3: every kernel integrates to 1). It is read through a lookup table with
/// linear interpolation (4096 samples per unit: interpolation error below 1e-7); `exact()` is
/// the direct formula, for tests. Integer arguments hit table samples exactly, so sinc's zeros
/// stay zeros and an interpolating kernel stays interpolating.
///
/// For a row of arguments one unit apart, d0 + i (a gather's texel centers where the footprint
/// is at most a texel, so k is not stretched), every lane has the same fractional position
/// between table samples. `unit_row` then reads them from a polyphase table (the filter bank of
/// a fixed-ratio resampler): phase p holds k(p / 4096 - R + i) for every lane i, the same table
/// samples the lookups interpolate, so a row is two loads and one interpolation per lane with no
/// gather, and its sum is interpolated from the phases' sums.

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace splat {

enum class Window { lanczos, hann, kaiser, none };
Window parse_window(const std::string& name, const std::string& where);
std::string to_string(Window w);

inline double sinc(double x) {
  if (std::abs(x) < 1e-12) return 1.0;
  double px = M_PI * x;
  return std::sin(px) / px;
}

class WindowedSinc;
/// The same table, under the name that fits a kernel given by its samples.
using KernelTable = WindowedSinc;

class WindowedSinc {
 public:
  WindowedSinc(double radius, Window window, double kaiser_beta = 6.0);
  /// A kernel given as its profile instead (a table kernel, kernel_table.hpp): `profile` samples
  /// k uniformly on [0, radius], the first at 0 and the last at the radius, read between them by
  /// linear interpolation, 0 beyond. Normalized as a separable factor (the integral over
  /// [-R, R] is 1) or, `radial`, as a radial profile (2 pi times the integral of k(r) r over
  /// [0, R] is 1). An InputError names `where` if it cannot be a kernel (fewer than 2 samples,
  /// a value not finite, an integral that is not positive).
  WindowedSinc(std::vector<double> profile, double radius, bool radial, const std::string& where);

  double radius() const { return m_radius; }
  /// Table lookup; zero for |x| >= radius.
  float operator()(float x) const { return lookup(m_table.data(), m_table_end, x); }
  /// The same lookup in a table passed by value: a loop over many x keeps table and end in
  /// registers (through stores to a float array the compiler would reload the members).
  static float lookup(const float* table, float table_end, float x) {
    const float ax = std::abs(x) * kSamplesPerUnit;
    if (ax >= table_end) return 0.0f;
    const int i = static_cast<int>(ax);
    const float f = ax - static_cast<float>(i);
    return table[i] + f * (table[i + 1] - table[i]);
  }
  /// The table, for batched lookups (sinc_batch.hpp): x maps to index |x| * kSamplesPerUnit,
  /// zero from table_end() on; table_last() is the last sample's index.
  const float* table() const { return m_table.data(); }
  float table_end() const { return m_table_end; }
  float table_last() const { return static_cast<float>(m_table.size() - 2); }
  static constexpr int kSamplesPerUnit = 4096;

  /// Lanes of a polyphase row: 2R + 1 rounded up to 8; 0 if there is no polyphase table (a
  /// radius past 7.5, or one off the table's grid of 1/4096).
  int unit_row_lanes() const { return m_phase_lanes; }
  /// w[i] = k(d0 + i) for i < n (n <= unit_row_lanes(); k is zero past the 2R + 1 lanes), for
  /// d0 in [-R, -R + 1): the table lookups' values, up to rounding. w holds n rounded up to 8.
  /// Returns the sum over all lanes, or NaN (writing nothing) if there is no table or d0 lies
  /// outside.
  float unit_row(float d0, float* __restrict w, int n) const {
    const float a = (d0 + m_radius_f) * kSamplesPerUnit;
    if (!(a >= 0.0f && a < static_cast<float>(kSamplesPerUnit)))
      return std::numeric_limits<float>::quiet_NaN();
    const int p = static_cast<int>(a);
    const float f = a - static_cast<float>(p);
    const float* __restrict lo = m_phases.data() + static_cast<size_t>(p) * m_phase_lanes;
    const float* __restrict hi = lo + m_phase_lanes;
    for (int b = 0; b < n; b += 8)  // whole batches of 8: a loop of two SSE steps, no remainder
      for (int i = b; i < b + 8; ++i) w[i] = lo[i] + f * (hi[i] - lo[i]);
    return m_phase_sums[p] + f * (m_phase_sums[p + 1] - m_phase_sums[p]);
  }
  /// The direct formula (same normalization).
  double exact(double x) const;
  /// Integral of the unnormalized sinc(x) w(x/R), the normalization divisor.
  double unnormalized_integral() const { return m_integral; }
  std::string to_string() const;

 private:
  double shape(double x) const;  // sinc(x) w(x/R), unnormalized

  void build_tables();

  double m_radius;
  Window m_window;
  double m_beta;
  std::vector<double> m_profile;  ///< a table kernel's samples on [0, R] (empty: the windowed sinc)
  bool m_radial = false;
  double m_integral = 1;
  float m_table_end = 0;
  std::vector<float> m_table;
  float m_radius_f = 0;
  int m_phase_lanes = 0;
  std::vector<float> m_phases;      ///< (kSamplesPerUnit + 1) rows of m_phase_lanes
  std::vector<float> m_phase_sums;  ///< each row's sum
};

/// Gaussian of standard deviation `sigma`, unnormalized: exp(-x^2 / (2 sigma^2)).
inline double gaussian(double x, double sigma) {
  return std::exp(-x * x / (2 * sigma * sigma));
}

/// The tent (linear B-spline), support (-1, 1), integral 1.
inline float tent(float x) {
  float a = 1.0f - std::abs(x);
  return a > 0.0f ? a : 0.0f;
}

/// The box of width 1 on [-1/2, 1/2): half-open, so lattice points are never counted twice.
inline float box(float x) {
  return (x >= -0.5f && x < 0.5f) ? 1.0f : 0.0f;
}

/// Catmull-Rom cubic (B = 0, C = 1/2), support (-2, 2), interpolating, integral 1.
inline double catmull_rom(double x) {
  double a = std::abs(x);
  if (a < 1) return 1.5 * a * a * a - 2.5 * a * a + 1;
  if (a < 2) return -0.5 * a * a * a + 2.5 * a * a - 4 * a + 2;
  return 0;
}

}  // namespace splat
