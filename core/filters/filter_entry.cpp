#include "core/filters/filter_entry.hpp"

namespace splat {

ParamInfo max_footprint_param() {
  return {"max_footprint", 16.0, "texels per axis filtered exactly; wider footprints use a pyramid level"};
}

double max_footprint_of(const Params& params) {
  return params.number_in("max_footprint", 1, 1e6);
}

}  // namespace splat
