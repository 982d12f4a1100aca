#pragma once
/// Deterministic pseudo-randomness for jitter: the same numbers for any thread count and order.

#include <cstdint>

namespace splat {

/// A 32-bit integer hash (Chris Wellons' lowbias32).
inline uint32_t hash32(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}

/// A uniform number in [0, 1) from a hash (24 bits).
inline double unit_from_hash(uint32_t h) {
  return (h >> 8) * (1.0 / 16777216.0);
}

}  // namespace splat
