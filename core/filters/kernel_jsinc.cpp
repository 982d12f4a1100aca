#include "core/filters/kernel_jsinc.hpp"

#include <fmt/format.h>

#include "core/filters/kernel_filter.hpp"
#include "core/filters/sinc_tables.hpp"

namespace splat {

FilterEntry jsinc_entry() {
  return {JsincKernel::name, "the paper's Jacobian-scaled sinc, Eq. 3 (separable along the texture axes)",
          sinc_params(true), [](const Params& p) -> std::unique_ptr<Filter> {
            JsincKernel k{shared_sinc(p),
                          parse_footprint_rule(p.choice("footprint", {"rows", "columns"}), p.where())};
            const std::string d =
                fmt::format("{}:radius={},window={},footprint={},max_footprint={}", JsincKernel::name,
                            k.k->radius(), p.text("window"), p.text("footprint"), max_footprint_of(p));
            return std::make_unique<KernelFilter<JsincKernel>>(d, k, max_footprint_of(p));
          }};
}

}  // namespace splat
