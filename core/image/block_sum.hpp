#pragma once
/// The texel loop of a separable gather (gather.hpp): a block of texel rows weighed by the
/// column weights ws and then by each row's weight wt. Built for any x86-64
/// and, where the CPU has AVX, with two texels to a register and two rows to a pass (half the
/// instructions, and each weight load serves two rows). Both give the same sums in the same
/// order, weighted_row_sum's, bit for bit: no FMA, and the AVX register's low half holds the
/// even texels' accumulator, the high half the odd texels'.

#include <cstddef>

#include "core/base/cpu_dispatch.hpp"
#include "core/image/simd.hpp"

namespace splat {

/// The portable build and the AVX build (core/base/cpu_dispatch.hpp).
using BlockSumFn = V4 (*)(const float*, V4*, const float*, const Rgba*, size_t, int, int);
extern const CpuDispatch<BlockSumFn> weighted_block_sum_builds;

/// sum over rows j < rows with wt[j] != 0, in order, of wt[j] * weighted_row_sum(ws broadcast,
/// row j, n), row j starting at first + j * stride. scratch holds n V4s: the broadcast column
/// weights where they do not fit in registers (the AVX build keeps up to 9 there).
inline V4 weighted_block_sum(const float* ws, V4* scratch, const float* wt, const Rgba* first, size_t stride,
                             int n, int rows) {
  return weighted_block_sum_builds.active()(ws, scratch, wt, first, stride, n, rows);
}

}  // namespace splat
