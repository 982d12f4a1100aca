/// The batched inner loops: a gather's rows of sinc weights (sinc_row) and its texel loop
/// (weighted_block_sum). Both must give the scalar code's values bit for bit on every machine,
/// so a render does not depend on which build the CPU picks.

#include <doctest/doctest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "block_sum.hpp"
#include "helpers.hpp"
#include "kernel1d.hpp"
#include "sinc_batch.hpp"

using namespace splat;

namespace {

// Equal bits, or both zero (a batched zero weight may be -0).
bool same(float a, float b) {
  return std::bit_cast<uint32_t>(a) == std::bit_cast<uint32_t>(b) || (a == 0.0f && b == 0.0f);
}

}  // namespace

TEST_CASE("sinc_row gives WindowedSinc's lookups times 1 / sigma, bit for bit, zero past the radius") {
  for (double radius : {2.0, 3.0}) {
    const WindowedSinc k(radius, Window::lanczos);
    // Magnified (inv 1), minified (inv 1/5.3) and a first offset past the support's left end.
    for (const auto [d0, inv] : {std::pair{-2.7f, 1.0f}, {-15.9f, 1.0f / 5.3f}, {-3.2f, 1.0f}}) {
      INFO("radius " << radius << " d0 " << d0 << " inv " << inv);
      const int n = 2 * kSincRowLanes + 3;  // two whole batches and a ragged one
      std::vector<float> w(3 * kSincRowLanes, 99.0f);
      sinc_row(k.table(), k.table_end(), k.table_last(), d0, inv, w.data(), 3 * kSincRowLanes);
      int mismatches = 0, nonzero = 0;
      for (int i = 0; i < n; ++i) {
        const float x = (d0 + static_cast<float>(i)) * inv;
        const float expected = k(x) * inv;
        if (!same(w[i], expected)) ++mismatches;
        if (std::abs(x) >= radius) CHECK(w[i] == 0.0f);
        nonzero += w[i] != 0.0f;
      }
      CHECK(mismatches == 0);
      CHECK(nonzero > 0);
    }
  }
}

TEST_CASE("weighted_block_sum: the build the CPU picks matches the SSE2 build and the sums, bit for bit") {
  const Image texels = test::noise_image(23, 9, 7);
  const Image weights = test::noise_image(23, 1, 8);
  INFO("AVX build chosen: " << weighted_block_sum_uses_avx());
  for (int n : {1, 2, 5, 6, 7, 16}) {
    for (int rows : {1, 2, 5, 8}) {
      INFO("n " << n << " rows " << rows);
      std::vector<V4> w4(n);
      for (int i = 0; i < n; ++i) w4[i] = V4::splat(weights.data()[i].r - 0.3f);
      std::vector<float> wt(rows);
      for (int j = 0; j < rows; ++j) wt[j] = j == 2 ? 0.0f : weights.data()[j].g - 0.4f;  // one zero row
      const Rgba* first = &texels.at(3, 0);
      const Rgba chosen = weighted_block_sum(w4.data(), wt.data(), first, texels.width(), n, rows).store();
      const Rgba sse2 = weighted_block_sum_sse2(w4.data(), wt.data(), first, texels.width(), n, rows).store();
      // The reference: the definition, row by row, through weighted_row_sum.
      V4 acc = V4::zero();
      double exact[4] = {0, 0, 0, 0};
      for (int j = 0; j < rows; ++j) {
        if (wt[j] != 0.0f)
          acc = acc + V4::splat(wt[j]) * weighted_row_sum(w4.data(), first + j * texels.width(), n);
        for (int i = 0; i < n; ++i)
          for (int c = 0; c < 4; ++c)
            exact[c] += double(wt[j]) * w4[i].store()[c] * first[j * texels.width() + i][c];
      }
      const Rgba reference = acc.store();
      for (int c = 0; c < 4; ++c) {
        CHECK(same(chosen[c], reference[c]));
        CHECK(same(sse2[c], reference[c]));
        CHECK(chosen[c] == doctest::Approx(exact[c]).epsilon(1e-5));
      }
    }
  }
}
