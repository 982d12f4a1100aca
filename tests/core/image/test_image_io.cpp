#include <doctest/doctest.h>

#include <filesystem>

#include "core/base/error.hpp"
#include "core/image/color.hpp"
#include "core/image/image_io.hpp"
#include "core/image/io/tiled_exr.hpp"
#include "helpers.hpp"

using namespace splat;
namespace fs = std::filesystem;

TEST_SUITE_BEGIN("unit");

TEST_CASE("8-bit sRGB tables are exact: decode is the formula, encode rounds in sRGB space") {
  const float* table = srgb8_to_linear_table();
  for (int i = 0; i < 256; ++i) {
    CHECK(table[i] == srgb_to_linear(i / 255.0f));
    CHECK(linear_to_srgb8(table[i]) == i);  // round trip of every code
  }
  for (int i = 0; i <= 100000; ++i) {
    const float c = i / 100000.0f;
    const int expected = static_cast<int>(std::lround(linear_to_srgb(c) * 255.0));
    if (std::abs(linear_to_srgb(c) * 255.0 - std::floor(linear_to_srgb(c) * 255.0) - 0.5) < 1e-4)
      continue;  // ties
    REQUIRE(linear_to_srgb8(c) == expected);
  }
  CHECK(linear_to_srgb8(-1.0f) == 0);
  CHECK(linear_to_srgb8(2.0f) == 255);
  CHECK(linear_to_srgb8(std::nanf("")) == 0);
}

TEST_CASE("PNG round trip: sRGB-encoded on save, decoded on load, 8-bit exact") {
  const std::string dir = test::temp_folder("io");
  Image img(5, 3);
  for (int i = 0; i < 15; ++i) img.data()[i] = {srgb_to_linear(i * 17 / 255.0f), i / 14.0f, 0.25f, 1.0f};
  WriteOptions wo;
  wo.channels = 3;
  write_image(dir + "/a.png", img, wo);
  LoadedImage back = read_image(dir + "/a.png", ColorSpace::automatic);
  CHECK(back.channels == 3);
  CHECK(back.decoded_srgb);
  CHECK(back.image.at(4, 2).r == srgb_to_linear(14 * 17 / 255.0f));
  // linear: stored codes are taken as they are.
  LoadedImage raw = read_image(dir + "/a.png", ColorSpace::linear);
  CHECK(raw.image.at(4, 2).r == doctest::Approx(14 * 17 / 255.0f));
  // No temporary file is left beside the output.
  int files = 0;
  for (auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  CHECK(files == 1);
}

TEST_CASE(
    "8-bit codes encoded block by block (encode8, write_image8) make write_image's file, byte for byte") {
  const std::string dir = test::temp_folder("io8");
  const Image img = test::noise_image(37, 21, 5);
  for (int channels : {1, 3, 4})
    for (ColorSpace cs : {ColorSpace::automatic, ColorSpace::linear}) {
      CAPTURE(channels);
      WriteOptions wo;
      wo.channels = channels;
      wo.colorspace = cs;
      write_image(dir + "/whole.png", img, wo);
      Image8 codes = make_image8(37, 21, wo);
      for (int y0 = 0; y0 < 21; y0 += 8)
        for (int x0 = 0; x0 < 37; x0 += 16) {
          Image block(std::min(16, 37 - x0), std::min(8, 21 - y0));
          for (int y = 0; y < block.height(); ++y)
            for (int x = 0; x < block.width(); ++x) block.at(x, y) = img.at(x0 + x, y0 + y);
          encode8(block, x0, y0, codes, wo);
        }
      write_image8(dir + "/blocks.png", codes, wo);
      CHECK(test::read_file(dir + "/whole.png") == test::read_file(dir + "/blocks.png"));
    }
}

TEST_CASE("EXR keeps linear floats and named extra channels") {
  const std::string dir = test::temp_folder("exr");
  Image img(4, 2, {0.123456f, 2.5f, -0.5f, 1.0f});
  WriteOptions wo;
  wo.extra = {{"weight", std::vector<float>(8, 0.75f)}};
  write_image(dir + "/a.exr", img, wo);
  LoadedImage back = read_image(dir + "/a.exr", ColorSpace::automatic);
  CHECK_FALSE(back.decoded_srgb);
  CHECK(back.image.at(3, 1).r == 0.123456f);
  CHECK(back.image.at(3, 1).g == 2.5f);
  CHECK(back.image.at(3, 1).b == -0.5f);
}

TEST_CASE("missing and unreadable files are input errors naming the file") {
  const std::string dir = test::temp_folder("bad");
  CHECK_THROWS_WITH_AS(read_image(dir + "/none.png", ColorSpace::automatic),
                       (dir + "/none.png: no such file").c_str(), InputError);
  std::FILE* f = std::fopen((dir + "/junk.png").c_str(), "w");
  std::fputs("not a png", f);
  std::fclose(f);
  CHECK_THROWS_AS(read_image(dir + "/junk.png", ColorSpace::automatic), InputError);
  CHECK_THROWS_AS(write_image(dir + "/no/such/folder/a.png", Image(2, 2), {}), InputError);
}

namespace {

uint32_t crc32_of(const std::string& bytes) {
  uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : bytes) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}

}  // namespace

TEST_CASE("a PNG header claiming more pixels than its file can hold is refused before allocating") {
  const std::string dir = test::temp_folder("claim");
  WriteOptions wo;
  wo.channels = 3;
  write_image(dir + "/a.png", Image(4, 4), wo);
  std::string png = test::read_file(dir + "/a.png");
  // IHDR's data starts at byte 16: width and height, big-endian; then its CRC over type + data.
  for (int k = 0; k < 2; ++k) {
    const uint32_t v = 16384;
    for (int b = 0; b < 4; ++b) png[16 + 4 * k + b] = static_cast<char>(v >> (24 - 8 * b));
  }
  const uint32_t crc = crc32_of(png.substr(12, 17));
  for (int b = 0; b < 4; ++b) png[29 + b] = static_cast<char>(crc >> (24 - 8 * b));
  std::FILE* f = std::fopen((dir + "/big.png").c_str(), "wb");
  std::fwrite(png.data(), 1, png.size(), f);
  std::fclose(f);
  CHECK_THROWS_WITH_AS(read_image(dir + "/big.png", ColorSpace::automatic),
                       doctest::Contains("the header claims 16384x16384 pixels, more than a file of"),
                       InputError);
}

TEST_CASE(
    "a tiled EXR takes its tiles in any order, reads back whole and by windows, and is there only when "
    "complete") {
  const std::string dir = test::temp_folder("tiled_exr");
  const std::string path = dir + "/t.exr";
  const int w = 70, h = 45, tile = 32;  // 3 x 2 tiles, the last column and row narrower
  auto value = [](int c, int x, int y) { return static_cast<float>(c * 10000 + y * 100 + x) * 0.5f; };
  WriteOptions wo;
  wo.metadata = {{"splat:test", "tiled"}};
  {
    TiledExrWriter out(path, w, h, tile, {"Z", "weight"}, wo);
    CHECK(out.channels() == std::vector<std::string>{"R", "G", "B", "A", "Z", "weight"});
    CHECK(out.tiles_left() == 6);
    // Bottom row first, right to left: as workers might finish them.
    for (int ty = 1; ty >= 0; --ty)
      for (int tx = 2; tx >= 0; --tx) {
        const int x0 = tx * tile, y0 = ty * tile, tw = std::min(tile, w - x0), th = std::min(tile, h - y0);
        std::vector<std::vector<float>> planes(6, std::vector<float>(static_cast<size_t>(tw) * th));
        std::vector<const float*> p;
        for (int c = 0; c < 6; ++c) {
          for (int y = 0; y < th; ++y)
            for (int x = 0; x < tw; ++x)
              planes[c][static_cast<size_t>(y) * tw + x] = value(c, x0 + x, y0 + y);
          p.push_back(planes[c].data());
        }
        if (tx == 1 && ty == 0)
          CHECK_THROWS_WITH_AS(out.write_tile(x0 + 1, y0, tw, th, p, "t"),
                               "t: tile at (33, 0) is not on the 32-pixel grid of the 70x45 image",
                               UsageError);
        if (tx == 2 && ty == 1)
          CHECK_THROWS_WITH_AS(out.write_tile(x0, y0, tile, th, p, "t"),
                               "t: tile at (64, 32) is 32x13; the file's tile there is 6x13", UsageError);
        CHECK_FALSE(std::filesystem::exists(path));  // not under its name while tiles are missing
        out.write_tile(x0, y0, tw, th, p, "t");
        if (tx == 0 && ty == 1)
          CHECK_THROWS_WITH_AS(out.write_tile(x0, y0, tw, th, p, "t"), "t: tile at (0, 32) is written twice",
                               UsageError);
      }
    out.finish();
  }
  const ExrChannels all = read_exr_channels(path);
  REQUIRE(all.channels.size() == 6);
  CHECK(all.width == w);
  int wrong = 0;
  const std::vector<std::string> order = {"A", "B", "G", "R", "Z", "weight"};  // the file's, alphabetical
  const std::vector<int> index = {3, 2, 1, 0, 4, 5};
  for (size_t k = 0; k < all.channels.size(); ++k) {
    CHECK(all.channels[k].name == order[k]);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        wrong += all.channels[k].values[static_cast<size_t>(y) * w + x] != value(index[k], x, y);
  }
  CHECK(wrong == 0);
  CHECK(read_metadata(path, "splat:test") == "tiled");
  const ExrChannels part = read_exr_channels(path, PixelWindow{30, 20, 67, 45});
  CHECK(part.width == 37);
  CHECK(part.height == 25);
  wrong = 0;
  for (int y = 0; y < 25; ++y)
    for (int x = 0; x < 37; ++x)
      wrong += part.channels[5].values[static_cast<size_t>(y) * 37 + x] != value(5, 30 + x, 20 + y);
  CHECK(wrong == 0);
  // A writer dropped with tiles missing leaves nothing behind, under its name or beside it.
  const std::string dropped = dir + "/dropped.exr";
  {
    TiledExrWriter out(dropped, w, h, tile, {}, wo);
    CHECK_THROWS_WITH_AS(out.finish(), (dropped + ": 6 of its 6 tiles are not written").c_str(), UsageError);
  }
  size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.path().filename() != "t.exr";
  CHECK(files == 0);
}

TEST_SUITE_END();
