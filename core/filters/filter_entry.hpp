#pragma once
/// A filter's registry entry (name, help, parameters, constructor), which each kernel or filter
/// file carries beside its code, and the parameters several of them share, declared once here.

#include "core/base/registry.hpp"
#include "core/filters/filter.hpp"

namespace splat {

using FilterEntry = RegistryEntry<Filter>;

/// `max_footprint`: the texels per axis a kernel filter filters exactly before it moves to a
/// coarser pyramid level (KernelFilter), 16 by default, in [1, 1e6].
ParamInfo max_footprint_param();
double max_footprint_of(const Params& params);

}  // namespace splat
