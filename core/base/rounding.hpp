#pragma once
/// Rounding to int for the hot loops' box bounds. Through a conversion toward zero, not
/// std::ceil and std::floor: without SSE4.1 (there is no -march) those are an emulated
/// sequence, about 130 instructions a splat in the splatter's rough box and 50 a lookup in the
/// gather's box. Arguments are bounded to +-1e9 first, so any finite value converts.

#include <algorithm>

namespace splat {

/// ceil(x) as an int, for |x| <= 1e9 (bounded to that first).
template <class T>
inline int ceil_int(T x) {
  const T c = std::clamp(x, T(-1e9), T(1e9));
  const int i = static_cast<int>(c);  // toward zero
  return i + (c > static_cast<T>(i));
}

/// floor(x) as an int, for |x| <= 1e9 (bounded to that first).
template <class T>
inline int floor_int(T x) {
  const T c = std::clamp(x, T(-1e9), T(1e9));
  const int i = static_cast<int>(c);
  return i - (c < static_cast<T>(i));
}

}  // namespace splat
