#pragma once
/// A memory budget checked before large allocations, so that an enormous image or texture gets a
/// clear error naming its place instead of an allocation failure halfway through a render.

#include <string>

#include <fmt/format.h>

#include "core/base/error.hpp"

namespace splat {

/// 12 GiB: half of the project machine's memory, room for the OS and a second job.
constexpr double kMemoryBudgetBytes = 12.0 * (1ull << 30);

/// InputError at `where` if `bytes` (an estimate) passes the budget; `what` says what needs them.
inline void check_memory_budget(double bytes, const std::string& where, const std::string& what) {
  if (bytes > kMemoryBudgetBytes)
    input_error(where, "{} needs about {:.1f} GiB, more than the {:.0f} GiB memory budget", what,
                bytes / (1ull << 30), kMemoryBudgetBytes / (1ull << 30));
}

}  // namespace splat
