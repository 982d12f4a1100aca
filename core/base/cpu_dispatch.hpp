#pragma once
/// One mechanism for the batched loops that have a build for a wider instruction set (the
/// gather's weighted_block_sum, the sinc tables' jsinc_weights and sinc_row, the splatter's
/// exact_offsets and add_rows). Each has a portable build, named X_portable, which GCC
/// vectorizes for SSE2, and one for AVX or AVX2, named X_avx / X_avx2; every build does the same
/// float operations in the same order (no FMA), so the choice changes speed, never a result.
/// The build is picked once, when the program loads, and called through one pointer: no
/// first-call guard in loops called once per lookup or splat.
///
/// Setting SPLAT_ISA=portable in the environment forces every portable build, so that a whole
/// run (the tool or the tests) can be checked on the builds any x86-64 machine runs.

namespace splat {

enum class Isa { portable, avx, avx2 };

const char* to_string(Isa isa);

/// Whether this CPU runs code built for `isa` (portable: always).
bool cpu_supports(Isa isa);

/// Whether SPLAT_ISA=portable was set when the program loaded.
bool portable_forced();

/// A loop's two builds and the one in use.
template <class Fn>
class CpuDispatch {
 public:
  CpuDispatch(Fn portable, Isa isa, Fn fast)
      : m_portable(portable),
        m_fast(fast),
        m_isa(isa),
        m_active(cpu_supports(isa) && !portable_forced() ? fast : portable) {}

  /// The build in use.
  Fn active() const { return m_active; }
  /// A build by name, whatever is in use (for tests); the fast one only where the CPU runs it.
  Fn portable() const { return m_portable; }
  Fn fast() const { return m_fast; }
  Isa fast_isa() const { return m_isa; }
  bool uses_fast() const { return m_active == m_fast; }

 private:
  Fn m_portable, m_fast;
  Isa m_isa;
  Fn m_active;
};

}  // namespace splat
