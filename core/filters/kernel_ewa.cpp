#include "core/filters/kernel_ewa.hpp"

#include <fmt/format.h>

#include "core/filters/kernel_filter.hpp"

namespace splat {

FilterEntry ewa_entry() {
  return {EwaKernel::name,
          "elliptical weighted average Gaussian, V = (J J^T + I)/4 (Heckbert; Zwicker et al.)",
          {{"cutoff", 2.0, "cut at this many standard deviations (Mahalanobis radius R_g)"},
           {"max_aniso", 0.0, "clamp the ellipse's axis ratio to this (0: no clamp)"},
           max_footprint_param()},
          [](const Params& p) -> std::unique_ptr<Filter> {
            const double cutoff = p.number_in("cutoff", 0.5, 6);
            EwaKernel k{std::make_shared<GaussianTable>(cutoff), cutoff, p.number_in("max_aniso", 0, 1e6)};
            const std::string d = fmt::format("{}:cutoff={},max_aniso={},max_footprint={}", EwaKernel::name,
                                              cutoff, k.max_aniso, max_footprint_of(p));
            return std::make_unique<KernelFilter<EwaKernel>>(d, k, max_footprint_of(p));
          }};
}

}  // namespace splat
