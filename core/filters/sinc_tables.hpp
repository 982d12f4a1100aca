#pragma once
/// The windowed sinc tables of the sinc filters (jsinc, jsinc-aniso) and the parameters that
/// choose them, declared once: a table is shared by every filter of the same (radius, window,
/// beta), since building one (its normalizing integral takes 2^16 evaluations) would be a fixed
/// cost of every filter made.

#include <memory>
#include <vector>

#include "core/base/params.hpp"
#include "core/filters/kernel1d.hpp"

namespace splat {

/// radius, window, beta; with `with_rule` also jsinc's footprint rule; then max_footprint.
std::vector<ParamInfo> sinc_params(bool with_rule);

/// The table of a spec's radius, window and beta.
std::shared_ptr<const WindowedSinc> shared_sinc(const Params& params);

/// Lanczos-3 at unit scale: jinc's interpolant near footprint 1.
std::shared_ptr<const WindowedSinc> shared_lanczos3();

}  // namespace splat
