#include "core/base/cpu_dispatch.hpp"

#include <cstdlib>
#include <cstring>

namespace splat {

const char* to_string(Isa isa) {
  switch (isa) {
    case Isa::avx:
      return "avx";
    case Isa::avx2:
      return "avx2";
    default:
      return "portable";
  }
}

bool cpu_supports(Isa isa) {
#if defined(__x86_64__)
  __builtin_cpu_init();  // may run before libgcc's own constructor has
  switch (isa) {
    case Isa::avx:
      return __builtin_cpu_supports("avx") != 0;
    case Isa::avx2:
      return __builtin_cpu_supports("avx2") != 0;
    default:
      return true;
  }
#else
  return isa == Isa::portable;
#endif
}

bool portable_forced() {
  static const bool forced = [] {
    const char* isa = std::getenv("SPLAT_ISA");
    return isa != nullptr && std::strcmp(isa, "portable") == 0;
  }();
  return forced;
}

}  // namespace splat
