#pragma once
/// The two ways a texture reaches the screen (docs/design.md): `backward`, every pixel mapped into
/// the texture and resampled there; `forward`, every texel splatted onto the screen.

#include <string>
#include <string_view>

#include "core/base/error.hpp"

namespace splat {

enum class Mapping { backward, forward };

inline const char* to_string(Mapping m) {
  return m == Mapping::forward ? "forward" : "backward";
}

/// "backward" or "forward"; anything else is a usage error at `where`.
inline Mapping parse_mapping(std::string_view text, const std::string& where) {
  if (text == "backward") return Mapping::backward;
  if (text == "forward") return Mapping::forward;
  usage_error(where, "unknown mapping '{}' (valid: backward, forward)", text);
}

}  // namespace splat
