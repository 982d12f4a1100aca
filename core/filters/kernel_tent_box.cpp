#include "core/filters/kernel_tent_box.hpp"

#include "core/filters/kernel_filter.hpp"

namespace splat {

namespace {

// The baselines have no parameters and never change level (their max_footprint is unbounded).
template <class K>
FilterEntry baseline_entry(const char* help) {
  return {K::name, help, {}, [](const Params&) -> std::unique_ptr<Filter> {
            return std::make_unique<KernelFilter<K>>(K::name, K{}, 1e30);
          }};
}

}  // namespace

FilterEntry tent_entry() {
  return baseline_entry<TentKernel>("bilinear reconstruction, no prefilter (an aliasing baseline)");
}

FilterEntry box_entry() {
  return baseline_entry<BoxKernel>("nearest texel, no prefilter (an aliasing baseline)");
}

}  // namespace splat
