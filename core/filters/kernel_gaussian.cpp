#include "core/filters/kernel_gaussian.hpp"

#include <fmt/format.h>

#include "core/filters/kernel_filter.hpp"

namespace splat {

FilterEntry gaussian_entry() {
  return {GaussianKernel::name,
          "a Gaussian scaled by the Jacobian as Eq. 3 scales the sinc (separable; smooth, blurs)",
          {{"sigma", 0.5, "standard deviation in texels at footprint 1"},
           {"cutoff", 3.0, "cut at this many standard deviations (renormalized to integral 1)"},
           max_footprint_param()},
          [](const Params& p) -> std::unique_ptr<Filter> {
            GaussianKernel k{p.number_in("sigma", 0.1, 4), p.number_in("cutoff", 1, 6)};
            const std::string d = fmt::format("{}:sigma={},cutoff={},max_footprint={}", GaussianKernel::name,
                                              k.sigma, k.cutoff, max_footprint_of(p));
            return std::make_unique<KernelFilter<GaussianKernel>>(d, k, max_footprint_of(p));
          }};
}

}  // namespace splat
