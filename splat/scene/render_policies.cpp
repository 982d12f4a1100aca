#include "splat/scene/render_policies.hpp"

#include "core/base/error.hpp"

namespace splat::policies {

void unknown(const char* what, std::string_view text, const std::string& valid, const std::string& where) {
  usage_error(where, "unknown {} '{}' (valid: {})", what, text, valid);
}

}  // namespace splat::policies
