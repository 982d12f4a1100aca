#include "core/filters/kernel1d.hpp"

#include <fmt/format.h>

#include "core/base/error.hpp"

namespace splat {

Window parse_window(const std::string& name, const std::string& where) {
  if (name == "lanczos") return Window::lanczos;
  if (name == "hann") return Window::hann;
  if (name == "kaiser") return Window::kaiser;
  if (name == "none") return Window::none;
  usage_error(where, "unknown window '{}' (valid: lanczos, hann, kaiser, none)", name);
}

std::string to_string(Window w) {
  switch (w) {
    case Window::lanczos:
      return "lanczos";
    case Window::hann:
      return "hann";
    case Window::kaiser:
      return "kaiser";
    case Window::none:
      return "none";
  }
  return "?";
}

namespace {

// Modified Bessel function of the first kind, order 0 (power series; converges fast for beta < 30).
double bessel_i0(double x) {
  double sum = 1, term = 1, q = x * x / 4;
  for (int k = 1; k < 60; ++k) {
    term *= q / (static_cast<double>(k) * k);
    sum += term;
    if (term < 1e-17 * sum) break;
  }
  return sum;
}

}  // namespace

double WindowedSinc::shape(double x) const {
  double r = std::abs(x) / m_radius;
  if (r >= 1) return 0;
  if (!m_profile.empty()) {
    const double t = r * static_cast<double>(m_profile.size() - 1);
    const size_t i = std::min(static_cast<size_t>(t), m_profile.size() - 2);
    return m_profile[i] + (t - static_cast<double>(i)) * (m_profile[i + 1] - m_profile[i]);
  }
  double w = 1;
  switch (m_window) {
    case Window::lanczos:
      w = sinc(r);
      break;
    case Window::hann:
      w = 0.5 + 0.5 * std::cos(M_PI * r);
      break;
    case Window::kaiser:
      w = bessel_i0(m_beta * std::sqrt(1 - r * r)) / bessel_i0(m_beta);
      break;
    case Window::none:
      w = 1;
      break;
  }
  // sin(pi n) is not exactly 0 in floating point: keep sinc's zeros exact.
  if (x == std::round(x) && x != 0) return 0;
  return sinc(x) * w;
}

WindowedSinc::WindowedSinc(double radius, Window window, double kaiser_beta)
    : m_radius(radius), m_window(window), m_beta(kaiser_beta) {
  // Composite Simpson over [-R, R] with 2^16 intervals: error far below float precision.
  const int n = 1 << 16;
  const double h = 2 * radius / n;
  double sum = shape(-radius) + shape(radius);
  for (int i = 1; i < n; ++i) sum += shape(-radius + i * h) * (i % 2 ? 4 : 2);
  m_integral = sum * h / 3;
  build_tables();
}

WindowedSinc::WindowedSinc(std::vector<double> profile, double radius, bool radial, const std::string& where)
    : m_radius(radius), m_window(Window::none), m_beta(0), m_profile(std::move(profile)), m_radial(radial) {
  if (m_profile.size() < 2)
    input_error(where, "a kernel profile needs at least 2 samples, got {}", m_profile.size());
  if (!(radius >= 0.5 && radius <= 16)) input_error(where, "radius {} is outside [0.5, 16] texels", radius);
  for (size_t i = 0; i < m_profile.size(); ++i)
    if (!std::isfinite(m_profile[i])) input_error(where, "profile sample {} is not finite", i);
  // Simpson over [0, R] with 2^16 intervals of the piecewise-linear profile: even for a
  // separable factor, 2 pi r for a radial one.
  const int n = 1 << 16;
  const double h = radius / n;
  auto f = [&](double x) { return shape(x) * (radial ? 2 * M_PI * x : 2.0); };
  double sum = f(0) + f(radius);
  for (int i = 1; i < n; ++i) sum += f(i * h) * (i % 2 ? 4 : 2);
  m_integral = sum * h / 3;
  if (!(m_integral > 0))
    input_error(where, "the profile's integral is {}, not positive: it cannot be normalized", m_integral);
  build_tables();
}

void WindowedSinc::build_tables() {
  const double radius = m_radius;
  const int samples = static_cast<int>(std::ceil(radius * kSamplesPerUnit));
  m_table.resize(samples + 2);
  for (int i = 0; i <= samples + 1; ++i)
    m_table[i] = static_cast<float>(shape(static_cast<double>(i) / kSamplesPerUnit) / m_integral);
  m_table_end = static_cast<float>(radius * kSamplesPerUnit);

  // The polyphase table: where R sits on the table's grid, phase p's lane i is the table sample
  // at |(i - R) 4096 + p|, zero from the radius on, as the lookups read it.
  const double grid = radius * kSamplesPerUnit;
  if (grid == std::round(grid) && radius <= 7.5) {
    const int r = static_cast<int>(grid);
    m_radius_f = static_cast<float>(radius);
    m_phase_lanes = (static_cast<int>(std::ceil(2 * radius)) + 1 + 7) / 8 * 8;
    m_phases.assign(static_cast<size_t>(kSamplesPerUnit + 1) * m_phase_lanes, 0.0f);
    m_phase_sums.assign(kSamplesPerUnit + 1, 0.0f);
    for (int p = 0; p <= kSamplesPerUnit; ++p) {
      double sum = 0;
      for (int i = 0; i < m_phase_lanes; ++i) {
        const int at = std::abs(i * kSamplesPerUnit - r + p);
        const float v = at < r ? m_table[at] : 0.0f;
        m_phases[static_cast<size_t>(p) * m_phase_lanes + i] = v;
        sum += v;
      }
      m_phase_sums[p] = static_cast<float>(sum);
    }
  }
}

double WindowedSinc::exact(double x) const {
  return shape(x) / m_integral;
}

std::string WindowedSinc::to_string() const {
  if (!m_profile.empty())
    return fmt::format("KernelTable(radius={}, samples={}, {})", m_radius, m_profile.size(),
                       m_radial ? "radial" : "separable");
  return fmt::format("WindowedSinc(radius={}, window={}{})", m_radius, splat::to_string(m_window),
                     m_window == Window::kaiser ? fmt::format(", beta={}", m_beta) : "");
}

}  // namespace splat
