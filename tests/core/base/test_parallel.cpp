/// The parallel helpers: tiles and buffers faulted in from several threads.

#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/base/huge_pages.hpp"
#include "core/base/parallel.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

TEST_CASE("assign_touched fills a fresh buffer, a reused one and one of huge pages with the value") {
  for (int threads : {1, 2}) {
    CAPTURE(threads);
    std::vector<float> v;
    assign_touched(v, 3'000'001, 2.5f, threads);  // 12 MB: several 2 MB chunks and a ragged end
    CHECK(v.size() == 3'000'001);
    CHECK(std::count(v.begin(), v.end(), 2.5f) == 3'000'001);
    assign_touched(v, 1000, -1.0f, threads);  // capacity kept: refilled, not faulted in again
    CHECK(v.size() == 1000);
    CHECK(std::count(v.begin(), v.end(), -1.0f) == 1000);
    std::vector<uint8_t, HugePageAllocator<uint8_t>> bytes(7, 9);
    assign_touched(bytes, 5'000'000, uint8_t{3}, threads);
    CHECK(bytes.size() == 5'000'000);
    CHECK(std::count(bytes.begin(), bytes.end(), uint8_t{3}) == 5'000'000);
  }
}

TEST_CASE("tiles cover the image once, row by row, the last ones cut to its edge") {
  const std::vector<Tile> tiles = make_tiles(100, 70, 32);
  REQUIRE(tiles.size() == 4 * 3);
  std::vector<int> hits(100 * 70, 0);
  for (const Tile& t : tiles)
    for (int y = t.y0; y < t.y1; ++y)
      for (int x = t.x0; x < t.x1; ++x) ++hits[y * 100 + x];
  CHECK(std::count(hits.begin(), hits.end(), 1) == 100 * 70);
  CHECK(tiles[3].x0 == 96);
  CHECK(tiles[3].x1 == 100);
  CHECK(tiles[11].y1 == 70);
}

TEST_SUITE_END();
