#pragma once
/// Table kernels: a kernel given by its profile's samples (from a file, `--filter
/// "table:file=k.txt,radius=3,shape=separable"`, or from Python, `splat.register_kernel`), made
/// into a filter of both mappings without compiling anything. The profile k is sampled uniformly
/// on [0, radius] in texels at footprint 1 and normalized to integral 1 (KernelTable). Two shapes:
///   separable: rho = k(ds / sigma_s) k(dt / sigma_t) / (sigma_s sigma_t), exactly `jsinc`'s
///     Jacobian scaling (Eq. 3), and `jsinc`'s kernel type with the table in place of the sinc, so
///     it runs through the same batched gathers and splats;
///   radial: rho = k(|S^-1 R^T du|) / (S1 S2), with J = R S V^T and S clamped to at least 1 as
///     `jsinc-aniso`'s axes: the profile turned about the footprint's centre and stretched along
///     its principal axes (an elliptical kernel, like EWA's but of any profile).

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "core/filters/filter.hpp"
#include "core/filters/filter_entry.hpp"
#include "core/filters/kernel1d.hpp"
#include "core/filters/kernel_jsinc_aniso.hpp"
#include "core/geometry/footprint.hpp"

namespace splat {

struct RadialTableKernel {
  std::shared_ptr<const KernelTable> k;

  using Footprint = ClampedAxes;  ///< jsinc-aniso's frame
  static constexpr const char* name = "table";
  static constexpr const char* spec = "table:shape=radial";  ///< the separable shape is jsinc's type
  static constexpr bool separable = false;

  Footprint footprint(const Mat2& jacobian) const { return clamped_axes(jacobian); }
  double extent(const Footprint& f) const { return std::max(f.a1, f.a2); }
  /// Bounding box of the ellipse |S^-1 R^T du| < R.
  Vec2 half_extent(const Footprint& f) const {
    const double r = k->radius();
    return {r * std::hypot(f.a1 * f.e1s, f.a2 * f.e2s), r * std::hypot(f.a1 * f.e1t, f.a2 * f.e2t)};
  }
  TurnedSupport turned_support(const Footprint& f) const { return turned_axes_support(f, k->radius()); }
  float weight(const Footprint& f, float ds, float dt) const {
    const float x1 = (f.e1s * ds + f.e1t * dt) * f.inv1, x2 = (f.e2s * ds + f.e2t * dt) * f.inv2;
    return (*k)(std::sqrt(x1 * x1 + x2 * x2)) * f.norm;
  }
};

enum class TableShape { separable, radial };
TableShape parse_table_shape(const std::string& name, const std::string& where);

/// A profile file: one sample a line (blank lines and lines starting with '#' skipped); an
/// InputError names the file and line of anything else.
std::vector<double> read_profile_file(const std::string& path);

/// jsinc's default profile, sinc(x) sinc(x / R) on [0, R], sampled 1024 times a texel: what
/// `table` reads without a file, so a table kernel can be set beside the built-in one.
std::vector<double> lanczos_profile(double radius);

/// The filter of a profile: `description` is its to_string (and the name in its files).
std::unique_ptr<Filter> make_table_filter(std::vector<double> profile, double radius, TableShape shape,
                                          double max_footprint, const std::string& description,
                                          const std::string& where);

/// The registry's `table`: a profile from a file.
FilterEntry table_entry();

}  // namespace splat
