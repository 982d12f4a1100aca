#include "core/filters/kernel_jsinc_aniso.hpp"

#include <fmt/format.h>

#include "core/filters/kernel_filter.hpp"
#include "core/filters/sinc_tables.hpp"

namespace splat {

FilterEntry jsinc_aniso_entry() {
  return {JsincAnisoKernel::name, "the sinc of Eq. 3 turned to the footprint's principal axes (SVD of J)",
          sinc_params(false), [](const Params& p) -> std::unique_ptr<Filter> {
            JsincAnisoKernel k{shared_sinc(p)};
            const std::string d =
                fmt::format("{}:radius={},window={},max_footprint={}", JsincAnisoKernel::name, k.k->radius(),
                            p.text("window"), max_footprint_of(p));
            return std::make_unique<KernelFilter<JsincAnisoKernel>>(d, k, max_footprint_of(p));
          }};
}

}  // namespace splat
