/// The batched inner loops: a gather's rows of sinc weights (sinc_row) and its texel loop
/// (weighted_block_sum). Both must give the scalar code's values bit for bit on every machine,
/// so a render does not depend on which build the CPU picks.

#include <doctest/doctest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "core/filters/kernel1d.hpp"
#include "core/filters/sinc_batch.hpp"
#include "core/image/block_sum.hpp"
#include "helpers.hpp"
#include "splat/forward/exact_offsets.hpp"
#include "splat/forward/polygon_band.hpp"
#include "splat/forward/splat_sums.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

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
    for (const auto& [d0, inv] : {std::pair{-2.7f, 1.0f}, {-15.9f, 1.0f / 5.3f}, {-3.2f, 1.0f}}) {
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

TEST_CASE("unit_row: the polyphase row equals the table lookups to 2e-7, and its sum the weights' sum") {
  for (double radius : {2.0, 3.0, 3.5, 4.0, 7.5}) {
    const WindowedSinc k(radius, Window::lanczos);
    const int lanes = k.unit_row_lanes();
    INFO("radius " << radius << " lanes " << lanes);
    REQUIRE(lanes == (static_cast<int>(std::ceil(2 * radius)) + 1 + 7) / 8 * 8);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> phase(0.0f, 1.0f);
    double worst = 0, worst_sum = 0;
    for (int trial = 0; trial < 2000; ++trial) {
      // d0 in [-R, -R + 1): the first texel center of a gather's box at a footprint of one texel;
      // the ends and a table sample exactly (an interpolating kernel must stay interpolating).
      const float d0 = trial == 0   ? static_cast<float>(-radius)
                       : trial == 1 ? std::nextafter(static_cast<float>(1 - radius), -1e9f)
                       : trial == 2 ? static_cast<float>(-radius + 0.25)
                                    : static_cast<float>(-radius) + phase(rng);
      std::vector<float> w(lanes, 99.0f);
      const int n = static_cast<int>(std::floor(radius - d0)) + 1;  // the texels with d0 + i <= R
      const float sum = k.unit_row(d0, w.data(), n);
      REQUIRE(std::isfinite(sum));
      double weights = 0;
      for (int i = 0; i < (n + 7) / 8 * 8; ++i) {
        const float expected = k(d0 + static_cast<float>(i));
        worst = std::max(worst, double(std::abs(w[i] - expected)));
        if (std::abs(d0 + static_cast<float>(i)) >= radius) CHECK(w[i] == 0.0f);
        weights += w[i];
      }
      worst_sum = std::max(worst_sum, std::abs(weights - sum));
      if (trial == 0 || trial == 2)  // on the table's samples: the samples themselves
        for (int i = 0; i < n; ++i) CHECK(w[i] == k(d0 + static_cast<float>(i)));
    }
    CHECK(worst <= 2e-7);
    CHECK(worst_sum <= 1e-6);
  }
  // Outside [-R, -R + 1), or without a table: NaN, nothing written.
  const WindowedSinc k3(3, Window::lanczos);
  std::vector<float> w(8, 99.0f);
  CHECK(std::isnan(k3.unit_row(-3.0001f, w.data(), 7)));
  CHECK(std::isnan(k3.unit_row(-2.0f, w.data(), 7)));
  CHECK(std::isnan(k3.unit_row(std::numeric_limits<float>::quiet_NaN(), w.data(), 7)));
  CHECK(w[0] == 99.0f);
  CHECK(WindowedSinc(8, Window::lanczos).unit_row_lanes() == 0);
  CHECK(WindowedSinc(3.00001, Window::lanczos).unit_row_lanes() == 0);
}

TEST_CASE("weighted_block_sum: the AVX build and the portable build give the sums, bit for bit") {
  const auto fast = test::fast_build(weighted_block_sum_builds);
  const Image texels = test::noise_image(23, 9, 7);
  const Image weights = test::noise_image(23, 1, 8);
  for (int n : {1, 2, 3, 4, 5, 6, 7, 8, 9, 16}) {  // every unrolled pass (1 to 4 pairs), odd and even
    for (int rows : {1, 2, 5, 8}) {
      INFO("n " << n << " rows " << rows);
      std::vector<V4> w4(n);
      for (int i = 0; i < n; ++i) w4[i] = V4::splat(weights.data()[i].r - 0.3f);
      std::vector<float> wt(rows);
      for (int j = 0; j < rows; ++j) wt[j] = j == 2 ? 0.0f : weights.data()[j].g - 0.4f;  // one zero row
      const Rgba* first = &texels.at(3, 0);
      std::vector<float> ws(n);
      for (int i = 0; i < n; ++i) ws[i] = w4[i].store()[0];
      std::vector<V4> scratch(n);
      const Rgba chosen = fast(ws.data(), scratch.data(), wt.data(), first, texels.width(), n, rows).store();
      const Rgba sse2 = weighted_block_sum_builds
                            .portable()(ws.data(), scratch.data(), wt.data(), first, texels.width(), n, rows)
                            .store();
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

TEST_CASE("add_rows adds a splat's rows to the sums as the scalar definition does, bit for bit") {
  // Three copies of the same blocked sums, filled by the build in use (AVX2 where the CPU has
  // it), the portable build (SSE2) and add_rows_scalar: splats of one to four rows, each row
  // 0 to 19 pixels (none, within a block, across two and three), starting anywhere, on a
  // width of 61 (7 whole blocks and 5 pixels past them); with zero weights, depths on, off and
  // behind the visible surface, nothing seen, and a non-finite color that a missed pixel must
  // not bring in, nor an infinite depth at a zero weight; with every plane kept, and with only
  // color, weight and `landed` (count, normal and depth not asked for).
  const int width = 61, height = 6, n = width * height;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::uniform_int_distribution<int> pick(0, 1 << 20);
  std::vector<float> visible(n), weight(4 * 20 + 8), depth(4 * 20 + 8);
  // nothing seen, a sheet's back seen (negated), or its front
  for (int i = 0; i < n; ++i)
    visible[i] = i % 7 == 3 ? std::numeric_limits<float>::infinity() : (i % 5 == 1 ? -1 : 1) * (1 + u(rng));
  for (size_t i = 0; i < weight.size(); ++i) {
    weight[i] = i % 5 == 2 ? 0.0f : u(rng) - 0.2f;
    // on the surface, off it by more than the tolerance, or no depth
    depth[i] = i % 6 == 1 ? 0.0f : (1 + u(rng)) * (i % 4 == 0 ? 1.5f : 1.001f);
    if (i % 10 == 7) depth[i] = std::numeric_limits<float>::infinity();  // at a zero weight
  }
  // The sums of the whole image, and of a window's tiles (held from image pixel (128, 21)).
  for (const auto& [x0, y0] : {std::pair{0, 0}, std::pair{128, 21}})
    for (bool planes : {true, false})
      for (bool coverage : {false, true})
        for (bool depth_test : {false, true}) {
          struct Buffers {
            bool planes;
            int x0, y0;
            std::vector<float> wc, w, wd, wn;
            std::vector<uint32_t> count;
            std::vector<uint8_t> landed;
            Sums sums(const std::vector<float>& visible) {
              if (!planes)
                return {wc.data(), w.data(), landed.data(), nullptr,
                        nullptr,   nullptr,  nullptr,       visible.data(),
                        x0,        y0,       width};
              return {wc.data(), w.data(),  landed.data(), count.data(),
                      wn.data(), wd.data(), nullptr,       visible.data(),
                      x0,        y0,        width};
            }
          };
          auto make = [&] {
            return Buffers{planes,
                           x0,
                           y0,
                           std::vector<float>(4 * n, 0.0f),
                           std::vector<float>(n, 0.0f),
                           std::vector<float>(n, 0.0f),
                           std::vector<float>(3 * n, 0.0f),
                           std::vector<uint32_t>(n, 0),
                           std::vector<uint8_t>(n, 0)};
          };
          const auto fast = test::fast_build(add_rows_builds);
          Buffers chosen = make(), portable = make(), scalar = make();
          for (int splat = 0; splat < 3000; ++splat) {
            const int rows = 1 + splat % 4, first_row = pick(rng) % (height - rows + 1);
            int16_t xa[4], xb[4];
            int k = 0;
            for (int r = 0; r < rows; ++r) {
              const int len = pick(rng) % 20;
              xa[r] = static_cast<int16_t>(pick(rng) % (width - len + 1)),
              xb[r] = static_cast<int16_t>(xa[r] + len);
              k += len;
            }
            const int m =
                pick(rng) % (static_cast<int>(weight.size()) - 8 - k + 1);  // where the weights come from
            for (int r = 0; r < rows; ++r)                                  // in the image's columns
              xa[r] = static_cast<int16_t>(xa[r] + x0), xb[r] = static_cast<int16_t>(xb[r] + x0);
            const SplatRows part{first_row + y0, rows, xa, xb, weight.data() + m, depth.data() + m};
            const float inf = std::numeric_limits<float>::infinity();
            const SplatAdd add{u(rng), u(rng),        splat % 9 == 0 ? inf : u(rng),
                               1,      u(rng) - 0.5f, 0.25f,
                               -0.75f, depth_test,    coverage,
                               0.02f,  splat % 3 == 1};
            fast(chosen.sums(visible), part, 1.25f, add);
            add_rows_builds.portable()(portable.sums(visible), part, 1.25f, add);
            add_rows_scalar(scalar.sums(visible), part, 1.25f, add);
          }
          INFO("origin " << x0 << "," << y0 << " planes " << planes << " coverage " << coverage
                         << " depth test " << depth_test);
          auto mismatches = [](const Buffers& a, const Buffers& b) {
            int count = 0;
            auto compare = [&](const std::vector<float>& x, const std::vector<float>& y) {
              for (size_t i = 0; i < x.size(); ++i)
                count += std::bit_cast<uint32_t>(x[i]) != std::bit_cast<uint32_t>(y[i]);
            };
            compare(a.wc, b.wc), compare(a.w, b.w), compare(a.wd, b.wd), compare(a.wn, b.wn);
            for (size_t i = 0; i < a.count.size(); ++i)
              count += a.count[i] != b.count[i] || a.landed[i] != b.landed[i];
            return count;
          };
          CHECK(mismatches(chosen, scalar) == 0);
          CHECK(mismatches(portable, scalar) == 0);
          int counted = 0, colored = 0, past_blocks = 0;
          int landed_not_counted = 0;
          for (int i = 0; i < n; ++i) {
            counted += scalar.landed[i], past_blocks += i % width >= 56 && scalar.w[i] != 0;
            landed_not_counted += planes && (scalar.landed[i] != 0) != (scalar.count[i] > 0);
          }
          for (float c : scalar.wc) colored += c != 0;
          CHECK(landed_not_counted == 0);  // landed is count > 0
          CHECK(counted > n * 3 / 4);      // the rows did add (no test passes on empty sums) ...
          CHECK(colored > 3 * n);          // ... to the color channels ...
          CHECK(past_blocks > 12);         // ... and past the last whole block
        }
}

TEST_CASE("blocked sums: every channel of every pixel has its own place, and unblock_row finds it") {
  for (int width : {5, 8, 16, 61}) {
    for (int channels : {3, 4}) {
      std::vector<int> seen(channels * width, 0);
      for (int x = 0; x < width; ++x)
        for (int c = 0; c < channels; ++c) ++seen[blocked_offset(x, c, channels, width)];
      CHECK(std::count(seen.begin(), seen.end(), 1) == channels * width);
      std::vector<float> row(channels * width), scratch(channels * width);
      for (int x = 0; x < width; ++x)
        for (int c = 0; c < channels; ++c) row[blocked_offset(x, c, channels, width)] = 10.0f * x + c;
      unblock_row(row.data(), width, channels, scratch.data());
      int wrong = 0;
      for (int x = 0; x < width; ++x)
        for (int c = 0; c < channels; ++c) wrong += row[channels * x + c] != 10.0f * x + c;
      CHECK(wrong == 0);
    }
  }
  // A whole block's channel is 8 floats in a row: one vector.
  CHECK(blocked_offset(9, 2, 4, 64) == 32 + 16 + 1);
}

TEST_CASE(
    "PolygonBand: a convex polygon's x-extent over a row's band, as the edge-by-edge definition gives it") {
  // Random convex polygons of 3 to 8 corners (some with a level or a vertical edge) against
  // bands above, across and below them; the definition clips each edge to the band in turn.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const float inf = std::numeric_limits<float>::infinity();
  int mismatches = 0, met = 0, missed = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const int n = 3 + trial % 6;
    std::vector<float> angle(n);
    for (float& a : angle) a = 6.2831853f * u(rng);
    std::sort(angle.begin(), angle.end());
    float qx[8], qy[8], qs[8];
    const float cx = 100 * u(rng), cy = 100 * u(rng), rx = 0.2f + 5 * u(rng), ry = 0.2f + 5 * u(rng);
    for (int i = 0; i < n; ++i) qx[i] = cx + rx * std::cos(angle[i]), qy[i] = cy + ry * std::sin(angle[i]);
    if (trial % 5 == 1) qy[1] = qy[0];  // a level edge
    if (trial % 5 == 2) qx[1] = qx[0];  // a vertical one
    for (int i = 0, j = n - 1; i < n; j = i++)
      qs[i] = qy[i] != qy[j] ? (qx[i] - qx[j]) / (qy[i] - qy[j]) : 0.0f;
    const PolygonBand band(qx, qy, qs, n);
    for (int b = 0; b < 8; ++b) {
      // A row's band, (py + 1/2) +- margin; half the bands of a polygon with a level edge hold it.
      const bool level = trial % 5 == 1 && b % 2 == 0;
      const int py = static_cast<int>(std::floor(level ? qy[0] - 0.5f : cy + (u(rng) - 0.5f) * 3 * ry));
      const float center = static_cast<float>(py) + 0.5f;
      const float margin = level ? std::abs(qy[0] - center) + 0.01f : 0.6f * u(rng);
      const float ya = center - margin, yb = center + margin;
      float xl = inf, xr = -inf;
      for (int i = 0, j = n - 1; i < n; j = i++) {
        const float ax = qx[j], ay = qy[j], bx = qx[i], by = qy[i];
        const float lo = std::max(std::min(ay, by), ya), hi = std::min(std::max(ay, by), yb);
        if (lo > hi) continue;
        float xlo = ax, xhi = bx;
        if (ay != by) xlo = ax + (lo - ay) * qs[i], xhi = ax + (hi - ay) * qs[i];
        xl = std::min({xl, xlo, xhi}), xr = std::max({xr, xlo, xhi});
      }
      float l = 0, r = 0;
      band.extents(py, 1, margin, &l, &r);
      const bool meets = l <= r;
      mismatches += meets != (xl <= xr);
      if (meets) mismatches += !same(l, xl) + !same(r, xr);
      (meets ? met : missed) += 1;
    }
  }
  CHECK(mismatches == 0);
  CHECK(met > 12000);  // both kinds of band were tried
  CHECK(missed > 4000);
}

TEST_CASE("jsinc_weights and sinc_row: the build in use gives the portable build's weights, bit for bit") {
  // Offsets inside the support, around its end (radius 2 at sigma 1.7: 3.4), far off it, and
  // not finite; 8-lane steps and a ragged remainder.
  const WindowedSinc k(2.0, Window::lanczos);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-4.0f, 4.0f);
  const int n = 8 * 9 + 5;
  std::vector<float> ds(n), dt(n);
  for (int m = 0; m < n; ++m) ds[m] = u(rng), dt[m] = u(rng);
  ds[3] = std::numeric_limits<float>::quiet_NaN(), dt[5] = std::numeric_limits<float>::infinity();
  ds[8] = 1e30f, dt[9] = -0.0f, ds[10] = 3.4f, dt[11] = -3.4f;
  const float inv_s = 1 / 1.7f, inv_t = 1.0f;
  std::vector<float> a(n), b(n), ra(n), rb(n);
  test::fast_build(jsinc_weights_builds)(k.table(), k.table_end(), k.table_last(), inv_s, inv_t, ds.data(),
                                         dt.data(), a.data(), n);
  jsinc_weights_builds.portable()(k.table(), k.table_end(), k.table_last(), inv_s, inv_t, ds.data(),
                                  dt.data(), b.data(), n);
  test::fast_build(sinc_row_builds)(k.table(), k.table_end(), k.table_last(), -3.9f, inv_s, ra.data(), n);
  sinc_row_builds.portable()(k.table(), k.table_end(), k.table_last(), -3.9f, inv_s, rb.data(), n);
  int mismatches = 0, nonzero = 0;
  for (int m = 0; m < n; ++m) {
    mismatches += !same(a[m], b[m]) + !same(ra[m], rb[m]);
    nonzero += (b[m] != 0) + (rb[m] != 0);
  }
  CHECK(mismatches == 0);
  CHECK(nonzero > n / 3);  // a third of the weights and a row's first seven are inside the support
}

TEST_CASE("exact_offsets: the build in use gives the portable build's offsets and depths, bit for bit") {
  // A tilted face map about the splat: pixels in front of the camera, behind it (w <= 0), cut
  // by the clip and kept, with and without depth.
  ExactMap map;
  const float rs[] = {0.9f, -0.35f, 0.02f}, rt[] = {0.3f, 1.1f, -0.04f}, rw[] = {0.013f, -0.21f, 1.0f};
  for (int c = 0; c < 3; ++c) map.rs[c] = rs[c], map.rt[c] = rt[c], map.rw[c] = rw[c];
  map.e2x = 0.6f, map.e2y = 0.8f, map.h2 = 2.5f;
  const int n = 8 * 12;
  std::vector<float> dx(n), dy(n);
  for (int m = 0; m < n; ++m)
    dx[m] = static_cast<float>(m % 12) - 5.5f, dy[m] = static_cast<float>(m / 12) * 1.3f - 2.1f;
  for (bool depth : {false, true}) {
    map.depth = depth;
    std::vector<float> a(3 * n), b(3 * n);
    test::fast_build(exact_offsets_builds)(map, dx.data(), dy.data(), n, 1e15f, a.data(), a.data() + n,
                                           a.data() + 2 * n);
    exact_offsets_builds.portable()(map, dx.data(), dy.data(), n, 1e15f, b.data(), b.data() + n,
                                    b.data() + 2 * n);
    INFO("depth " << depth);
    int mismatches = 0, far = 0, behind = 0;
    for (int m = 0; m < 3 * n; ++m)
      mismatches += std::bit_cast<uint32_t>(a[m]) != std::bit_cast<uint32_t>(b[m]);
    for (int m = 0; m < n; ++m) far += b[m] == 1e15f, behind += rw[0] * dx[m] + rw[1] * dy[m] + rw[2] <= 0;
    CHECK(mismatches == 0);
    CHECK(far > behind);  // the clip cut some pixels in front of the camera
    CHECK(behind > 0);
    CHECK(far < n);
  }
}

TEST_SUITE_END();
