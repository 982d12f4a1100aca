#pragma once
/// What the CPU can run, asked once: the batched loops (block_sum, sinc_batch, the splatter's
/// exact_offsets) pick an AVX or AVX2 build once and keep it. Every build gives
/// the same results bit for bit, so the choice changes speed only.

namespace splat {

inline bool cpu_has_avx() {
#if defined(__x86_64__)
  static const bool yes = [] {
    __builtin_cpu_init();  // may run before libgcc's own constructor has
    return __builtin_cpu_supports("avx") != 0;
  }();
  return yes;
#else
  return false;
#endif
}

inline bool cpu_has_avx2() {
#if defined(__x86_64__)
  static const bool yes = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return yes;
#else
  return false;
#endif
}

}  // namespace splat
