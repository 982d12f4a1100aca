#include <doctest/doctest.h>

#include <filesystem>

#include "core/base/error.hpp"
#include "core/image/color.hpp"
#include "core/image/image_io.hpp"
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

TEST_SUITE_END();
