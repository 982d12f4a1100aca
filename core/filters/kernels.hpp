#pragma once
/// The one list of texture-space kernels (docs/adding-a-kernel.md). Each becomes a filter of the
/// registry (KernelFilter<K>) usable by both mappings: the registry's "forward" capability, the
/// forward renderer's dispatch, the "backward only" messages and the kernel tests' templates
/// are all derived from this list.

#include <string>
#include <tuple>
#include <type_traits>

#include "core/filters/kernel.hpp"
#include "core/filters/kernel_ewa.hpp"
#include "core/filters/kernel_filter.hpp"
#include "core/filters/kernel_gaussian.hpp"
#include "core/filters/kernel_jinc.hpp"
#include "core/filters/kernel_jsinc.hpp"
#include "core/filters/kernel_jsinc_aniso.hpp"
#include "core/filters/kernel_table.hpp"
#include "core/filters/kernel_tent_box.hpp"

namespace splat {

using SplatKernels = std::tuple<JsincKernel, JsincAnisoKernel, JincKernel, EwaKernel, GaussianKernel,
                                RadialTableKernel, TentKernel, BoxKernel>;

/// f.template operator()<K...>() with K... the list's kernels: the one way the code below (and the
/// tests) walk the list, without making a kernel.
template <class F>
decltype(auto) apply_kernel_types(F&& f) {
  return [&]<class... K>(std::type_identity<std::tuple<K...>>) -> decltype(auto) {
    static_assert((TextureKernel<K> && ...), "every kernel of the list is a TextureKernel");
    return f.template operator()<K...>();
  }(std::type_identity<SplatKernels>{});
}

/// Calls visit(kernel_filter) with `f` as the KernelFilter<K> it is and returns true, or returns
/// false when `f` is not made of a kernel of the list (trilinear, oiio, supersample).
template <class F>
bool visit_kernel_filter(const Filter& f, F&& visit) {
  return apply_kernel_types([&]<class... K>() {
    return ([&] {
      if (auto* k = dynamic_cast<const KernelFilter<K>*>(&f)) return visit(*k), true;
      return false;
    }() || ...);
  });
}

/// The registry SPEC that makes K's filter with its defaults: K::spec where a kernel shares its
/// registry entry with another (the radial table kernel is "table:shape=radial"), else K::name.
template <class K>
constexpr const char* kernel_spec() {
  if constexpr (requires { K::spec; })
    return K::spec;
  else
    return K::name;
}

/// Whether `name` is one of the list's kernels.
inline bool is_kernel_name(const std::string& name) {
  return apply_kernel_types([&]<class... K>() { return ((name == K::name) || ...); });
}

/// "jsinc, jsinc-aniso, jinc, ewa, gaussian, table, tent or box": the list in words, for messages.
inline std::string kernel_names_in_words() {
  return apply_kernel_types([]<class... K>() {
    std::string s;
    size_t i = 0;
    ((s += (i == 0 ? "" : i + 1 == sizeof...(K) ? " or " : ", ") + std::string(K::name), ++i), ...);
    return s;
  });
}

}  // namespace splat
