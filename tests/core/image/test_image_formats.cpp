// The own readers and writers of PNG, JPEG, TIFF and EXR (core/image/io/) against OpenImageIO's, which
// the tests link directly: the same bytes written, the same samples read, and the layouts they
// leave to OpenImageIO read through its module.
#include <doctest/doctest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <cmath>

#include "core/base/error.hpp"
#include "core/image/color.hpp"
#include "core/image/image_io.hpp"
#include "core/image/io/formats.hpp"
#include "core/image/io/oiio_module.hpp"
#include "core/image/text.hpp"
#include "helpers.hpp"

using namespace splat;
namespace OIIO = OIIO_NAMESPACE;

namespace {

// A file of `spec` written by OpenImageIO itself from float `values`.
void oiio_write(const std::string& path, const OIIO::ImageSpec& spec, const std::vector<float>& values) {
  auto out = OIIO::ImageOutput::create(path);
  REQUIRE(out);
  REQUIRE(out->open(path, spec));
  REQUIRE(out->write_image(OIIO::TypeDesc::FLOAT, values.data()));
  REQUIRE(out->close());
}

// A w x h file of `nc` channels written by OpenImageIO itself from `values` in [0, 1].
void oiio_write(const std::string& path, int w, int h, int nc, OIIO::TypeDesc format,
                const std::vector<float>& values, int tile = 0) {
  OIIO::ImageSpec spec(w, h, nc, format);
  if (tile) spec.tile_width = spec.tile_height = tile;
  oiio_write(path, spec, values);
}

std::vector<float> ramp(int w, int h, int nc) {
  std::vector<float> v(static_cast<size_t>(w) * h * nc);
  for (size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>((i * 37 % 1021) / 1020.0);
  return v;
}

FilePixels oiio_read(const std::string& path) {
  FilePixels out;
  std::string error;
  REQUIRE_MESSAGE(oiio::module("test").read(path, out, error), error);
  return out;
}

void check_same_samples(const FilePixels& a, const FilePixels& b) {
  CHECK(a.width == b.width);
  CHECK(a.height == b.height);
  CHECK(a.channels == b.channels);
  CHECK(a.float_data == b.float_data);
  CHECK(a.codes.size() == b.codes.size());
  CHECK(a.values.size() == b.values.size());
  CHECK((a.codes == b.codes));
  CHECK((a.values == b.values));
}

}  // namespace

TEST_SUITE_BEGIN("oiio");

TEST_CASE(
    "own readers give OpenImageIO's samples: PNG 8 and 16 bit, JPEG, TIFF 8, 16 and float, EXR half and "
    "float") {
  const std::string d = test::temp_folder("formats-read");
  struct Case {
    std::string name;
    int nc;
    OIIO::TypeDesc type;
  };
  const std::vector<Case> cases = {
      {"gray.png", 1, OIIO::TypeDesc::UINT8},   {"rgb.png", 3, OIIO::TypeDesc::UINT8},
      {"rgb16.png", 3, OIIO::TypeDesc::UINT16}, {"gray16.png", 1, OIIO::TypeDesc::UINT16},
      {"rgb.jpg", 3, OIIO::TypeDesc::UINT8},    {"gray.jpg", 1, OIIO::TypeDesc::UINT8},
      {"rgb.tif", 3, OIIO::TypeDesc::UINT8},    {"rgb16.tif", 3, OIIO::TypeDesc::UINT16},
      {"rgbf.tif", 3, OIIO::TypeDesc::FLOAT},   {"gray.tif", 1, OIIO::TypeDesc::UINT8},
      {"rgb.exr", 3, OIIO::TypeDesc::FLOAT},    {"rgba-half.exr", 4, OIIO::TypeDesc::HALF},
  };
  for (const Case& c : cases) {
    CAPTURE(c.name);
    const std::string path = d + "/" + c.name;
    oiio_write(path, 23, 17, c.nc, c.type, ramp(23, 17, c.nc));
    const FilePixels theirs = oiio_read(path);
    std::optional<FilePixels> ours;
    switch (format_of_content(path)) {
      case FileFormat::png:
        ours = read_png(path);
        break;
      case FileFormat::jpeg:
        ours = read_jpeg(path);
        break;
      case FileFormat::tiff:
        ours = read_tiff(path);
        break;
      case FileFormat::exr:
        ours = read_exr(path);
        break;
      case FileFormat::other:
        FAIL("not recognized by its signature");
    }
    REQUIRE(ours);
    check_same_samples(*ours, theirs);
    // And the images read_image makes of them (decoded from sRGB where 8- or 16-bit).
    CHECK(read_image(path, ColorSpace::automatic).decoded_srgb == !theirs.float_data);
  }
}

TEST_CASE("layouts the own readers leave to OpenImageIO are read through its module: tiled TIFF, EXR of Z") {
  const std::string d = test::temp_folder("formats-fallback");
  oiio_write(d + "/tiled.tif", 40, 24, 3, OIIO::TypeDesc::UINT8, ramp(40, 24, 3), 16);
  CHECK_FALSE(read_tiff(d + "/tiled.tif"));
  const LoadedImage tiled = read_image(d + "/tiled.tif", ColorSpace::linear);
  CHECK(tiled.image.at(5, 7).g == oiio_read(d + "/tiled.tif").codes[(7 * 40 + 5) * 3 + 1] / 255.0f);
  {
    OIIO::ImageSpec spec(8, 4, 1, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"Z"};
    auto out = OIIO::ImageOutput::create(d + "/z.exr");
    std::vector<float> z(32, 7.5f);
    REQUIRE(
        (out->open(d + "/z.exr", spec) && out->write_image(OIIO::TypeDesc::FLOAT, z.data()) && out->close()));
  }
  CHECK_FALSE(read_exr(d + "/z.exr"));
  CHECK(read_image(d + "/z.exr", ColorSpace::automatic).image.at(3, 2).r == 7.5f);
}

TEST_CASE(
    "EXRs at their compression's best ratio are read: a flat 2048x2048 RGBA float image, ZIP, RLE, PXR24") {
  // The claimed-size check bounds each compression's ratio; a black image is its best case
  // (here ZIP about 990 to 1, PXR24 about 1300, RLE about 64), past the check's 1 MB slack.
  const std::string d = test::temp_folder("formats-exr-ratio");
  const int n = 2048;
  const std::vector<float> flat(static_cast<size_t>(n) * n * 4, 0.0f);
  for (const std::string c : {"zip", "rle", "pxr24"}) {
    OIIO::ImageSpec spec(n, n, 4, OIIO::TypeDesc::FLOAT);
    spec.attribute("compression", c);
    const std::string path = d + "/" + c + ".exr";
    oiio_write(path, spec, flat);
    CAPTURE(c);
    CHECK(std::filesystem::file_size(path) * 60 < flat.size() * sizeof(float));
    const auto ours = read_exr(path);
    REQUIRE(ours);
    CHECK(ours->values == flat);
  }
}

TEST_CASE("an EXR whose data window lies far from the origin is read pixel for pixel") {
  // What the fuzzer found: a data window far from the origin (here y = 1e9, 20000 pixels wide)
  // put the reader's base pointer (the array minus the origin times the strides) outside the
  // address space.
  const std::string d = test::temp_folder("formats-far-window");
  const int w = 20000, h = 2;
  std::vector<float> values = ramp(w, h, 3);
  for (const auto& [x0, y0] : {std::pair{0, 1000000000}, std::pair{-1000000000, -1000000000}}) {
    OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::FLOAT);
    spec.x = x0;
    spec.y = y0;
    const std::string path = d + "/far" + std::to_string(x0) + ".exr";
    oiio_write(path, spec, values);
    const auto ours = read_exr(path);
    REQUIRE(ours);
    REQUIRE((ours->width == w && ours->height == h && ours->channels == 3));
    CHECK(ours->values == values);
  }
}

TEST_CASE(
    "own PNG and EXR writers write OpenImageIO's bytes: 1 to 4 channels, sRGB and linear, metadata, "
    "matrices") {
  const std::string d = test::temp_folder("formats-write");
  const Image img = test::noise_image(29, 13, 3);
  for (int channels : {1, 2, 3, 4})
    for (bool srgb : {true, false}) {
      CAPTURE(channels);
      CAPTURE(srgb);
      WriteOptions wo;
      wo.channels = channels;
      wo.colorspace = srgb ? ColorSpace::srgb : ColorSpace::linear;
      wo.metadata = {
          {"Software", "splat test"}, {"splat:scene_json", "{\"a\": [1, 2]}"}, {"oiio:ColorSpace", "sRGB"}};
      wo.matrices = {{"worldToCamera", {1, 0, 0, 0, 0, 0.5f, 0.25f, 0, 0, -0.25f, 0.5f, 0, 0, -1, -4, 1}}};
      if (channels == 3) wo.extra = {{"weight", std::vector<float>(29 * 13, 0.75f)}};
      for (const std::string ext : {".png", ".exr"}) {
        CAPTURE(ext);
        if (ext == ".png" && !wo.extra.empty()) continue;
        const std::string ours = d + "/ours" + ext, theirs = d + "/theirs" + ext;
        write_image(ours, img, wo);
        // The same samples handed to OpenImageIO's writer through the module.
        const bool float_format = ext == ".exr";
        Image8 codes = make_image8(29, 13, wo);
        encode8(img, 0, 0, codes, wo);
        std::vector<float> floats;
        const int nc = channels + static_cast<int>(wo.extra.size());
        for (size_t i = 0; i < img.pixel_count(); ++i) {
          const Rgba c = img.data()[i];
          const float rgba[4] = {c.r, c.g, c.b, c.a}, gray_alpha[2] = {c.r, c.a};
          auto enc = [&](float v) { return srgb ? linear_to_srgb(v) : v; };
          for (int k = 0; k < channels; ++k) {
            const bool alpha = (channels == 2 && k == 1) || (channels == 4 && k == 3);
            const float v = channels <= 2 ? gray_alpha[k] : rgba[k];
            floats.push_back(alpha ? v : enc(v));
          }
          for (const auto& e : wo.extra) floats.push_back(e.values[i]);
        }
        REQUIRE(floats.size() == img.pixel_count() * nc);
        FileToWrite file;
        file.width = 29, file.height = 13, file.color_channels = channels;
        file.float_format = float_format, file.srgb = srgb, file.options = &wo;
        file.data = float_format ? static_cast<const void*>(floats.data()) : codes.values.data();
        std::string error;
        REQUIRE_MESSAGE(oiio::module("test").write(theirs, theirs, file, error), error);
        CHECK(test::read_file(ours) == test::read_file(theirs));
      }
    }
}

TEST_CASE(
    "straight alpha: a PNG's colour is multiplied by alpha in linear light on load, divided on writing, "
    "codes kept") {
  const std::string d = test::temp_folder("formats-alpha");
  std::vector<float> v = ramp(31, 9, 4);
  for (size_t i = 3; i < v.size(); i += 4) v[i] = (i / 4 % 9) / 8.0f;  // alpha 0 to 1 in ninths
  oiio_write(d + "/a.png", 31, 9, 4, OIIO::TypeDesc::UINT8, v);
  const FilePixels file = *read_png(d + "/a.png");
  CHECK_FALSE(file.associated);
  const LoadedImage img = read_image(d + "/a.png", ColorSpace::automatic);
  const Rgba c = img.image.at(4, 6);
  const unsigned char* code = &file.codes[(6 * 31 + 4) * 4];
  CHECK(c.a == code[3] / 255.0f);
  CHECK(c.g == srgb8_to_linear_table()[code[1]] * c.a);
  WriteOptions wo;
  wo.channels = 4;
  write_image(d + "/b.png", img.image, wo);
  const FilePixels back = *read_png(d + "/b.png");
  // Every code comes back where alpha is not 0 (there the colour is gone: 0).
  int kept = 0, total = 0;
  for (size_t i = 0; i < back.codes.size(); i += 4) {
    if (file.codes[i + 3] == 0) continue;
    ++total;
    kept += std::equal(&back.codes[i], &back.codes[i + 4], &file.codes[i]);
  }
  CHECK(total > 200);
  CHECK(kept == total);
}

TEST_CASE(
    "own TIFF and JPEG writers: TIFF floats exact, JPEG as OpenImageIO encodes it, both read back by "
    "OpenImageIO alike") {
  const std::string d = test::temp_folder("formats-tiff-jpeg");
  Image img(32, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x)  // smooth in sRGB codes: JPEG's best case
      img.at(x, y) = {srgb_to_linear(x / 31.0f), srgb_to_linear(y / 31.0f), 0.5f, 1.0f};
  WriteOptions wo;
  wo.channels = 3;
  write_image(d + "/f.tif", img, wo);  // TIFF holds floats (as EXR), linear
  CHECK(read_image(d + "/f.tif", ColorSpace::automatic).image.at(7, 9).r == img.at(7, 9).r);
  check_same_samples(*read_tiff(d + "/f.tif"), oiio_read(d + "/f.tif"));
  write_image(d + "/a.jpg", img, wo);
  const FilePixels jpeg = *read_jpeg(d + "/a.jpg");
  check_same_samples(jpeg, oiio_read(d + "/a.jpg"));
  // OpenImageIO's JPEG of the same codes (quality 98, 4:2:0) decodes to the same samples.
  Image8 codes = make_image8(32, 32, wo);
  encode8(img, 0, 0, codes, wo);
  FileToWrite file;
  file.width = file.height = 32, file.color_channels = 3, file.srgb = true;
  file.data = codes.values.data(), file.options = &wo;
  std::string error;
  REQUIRE_MESSAGE(oiio::module("test").write(d + "/theirs.jpg", d + "/theirs.jpg", file, error), error);
  check_same_samples(jpeg, *read_jpeg(d + "/theirs.jpg"));
  double worst = 0;
  for (size_t i = 0; i < jpeg.codes.size(); ++i)
    worst = std::max(worst, std::abs(jpeg.codes[i] - double(codes.values[i])));
  CHECK(worst <= 4);  // chroma at half resolution (4:2:0) costs a few codes where colour changes
}

TEST_CASE("damaged files of each format are one InputError naming the file") {
  const std::string d = test::temp_folder("formats-bad");
  Image img = test::noise_image(64, 64, 9);
  WriteOptions wo;
  wo.channels = 3;
  for (const std::string ext : {".png", ".jpg", ".tif", ".exr"}) {
    CAPTURE(ext);
    const std::string path = d + "/a" + ext;
    write_image(path, img, wo);
    const std::string bytes = test::read_file(path);
    std::FILE* f = std::fopen(path.c_str(), "wb");
    std::fwrite(bytes.data(), 1, bytes.size() / 2, f);  // cut in half
    std::fclose(f);
    try {
      (void)read_image(path, ColorSpace::automatic);
      // libjpeg fills a cut stream with grey and warns; every other reader must refuse it.
      CHECK(ext == ".jpg");
    } catch (const InputError& e) {
      CHECK(std::string(e.what()).rfind(path + ": ", 0) == 0);
      CHECK(std::string(e.what()).find('\n') == std::string::npos);
    }
  }
}

namespace {

// The one-line error reading the fuzz corpus's regression input `name` gives ("" if none).
std::string refusal_of_seed(const std::string& name) {
  const std::string path = std::string(SPLAT_SOURCE_DIR) + "/tests/fuzz/corpus/image/" + name;
  try {
    (void)read_image(path, ColorSpace::automatic);
  } catch (const InputError& e) {
    const std::string what = e.what();
    return what.rfind(path + ": ", 0) == 0 ? what.substr(path.size() + 2) : what;
  }
  return "";
}

}  // namespace

TEST_CASE(
    "an EXR attribute, an EXR's pixels or a PNG chunk claiming more bytes than the file holds is refused "
    "before "
    "its library "
    "allocates it") {
  // The fuzzer's finds (tests/fuzz/corpus/image): 277 bytes of EXR whose 'capDate' string says
  // 1.9 GB (OpenEXR took 2 GB and 10 s to fail), 426 of PNG whose text chunk says 1.7 GB
  // (libpng took that and 4 s).
  CHECK(
      refusal_of_seed("regress-exr-attribute-size") ==
      "cannot read image: OpenEXR header attribute 'capDate' (string) claims 1879048211 bytes, the file has "
      "250 left");
  // And 1,066 bytes of ZIP-compressed EXR claiming 8146464x2 float RGB pixels (195 MB; deflate
  // gives back at most 1032 bytes a byte), refused from its header before OpenEXR's InputFile,
  // which makes line buffers for the whole data window as it opens a file.
  CHECK(refusal_of_seed("regress-exr-claimed-pixels") ==
        "the header claims 8146464x2 pixels, more than a file of 1066 bytes can hold (truncated or damaged)");
  CHECK(refusal_of_seed("regress-png-chunk-length") ==
        "cannot read image: PNG chunk 'tEXt' at byte 159 claims 1761607715 bytes, the file has 255 left");
  // Good files pass: splat's own EXR and PNG, their metadata read back.
  const std::string d = test::temp_folder("formats-lengths");
  WriteOptions wo;
  wo.metadata = {{"splat:note", std::string(1000, 'x')}};
  for (const std::string ext : {".exr", ".png"}) {
    write_image(d + "/a" + ext, test::noise_image(8, 8, 1), wo);
    CHECK(read_metadata(d + "/a" + ext, "splat:note") == std::string(1000, 'x'));
    CHECK(read_image(d + "/a" + ext, ColorSpace::automatic).image.width() == 8);
  }
}

TEST_CASE("text drawn with FreeType has OpenImageIO render_text's pixels and text_size's box") {
  const Font font("DejaVuSans");
  const std::string text = "Pacific Graphics 2002";
  for (int size : {14, 18, 57}) {
    CAPTURE(size);
    const OIIO::ROI roi = OIIO::ImageBufAlgo::text_size(text, size, "DejaVuSans");
    const TextBox box = font.measure(text, size);
    CHECK(box.x0 == roi.xbegin);
    CHECK(box.x1 == roi.xend);
    CHECK(box.y0 == roi.ybegin);
    CHECK(box.y1 == roi.yend);
    const int w = 700, h = 90;
    OIIO::ImageBuf buf(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT));
    const float paper[3] = {0.9f, 0.85f, 0.7f}, ink[3] = {0.05f, 0.1f, 0.3f};
    OIIO::ImageBufAlgo::fill(buf, paper);
    OIIO::ImageBufAlgo::render_text(buf, w / 2, h / 2, text, size, "DejaVuSans", ink,
                                    OIIO::ImageBufAlgo::TextAlignX::Center,
                                    OIIO::ImageBufAlgo::TextAlignY::Center);
    OIIO::ImageBufAlgo::render_text(buf, 3, 20, "x", size, "DejaVuSans", ink);
    std::vector<float> theirs(w * h * 3), ours(w * h * 3);
    buf.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, theirs.data());
    for (size_t i = 0; i < ours.size(); i += 3)
      ours[i] = paper[0], ours[i + 1] = paper[1], ours[i + 2] = paper[2];
    font.draw({ours.data(), w, h, 3}, w / 2, h / 2, text, size, ink, TextAlign::center);
    font.draw({ours.data(), w, h, 3}, 3, 20, "x", size, ink);
    CHECK((ours == theirs));
    long inked = 0;  // pixels the text changed
    for (size_t i = 0; i < ours.size(); i += 3) inked += ours[i] != paper[0];
    CHECK(inked > 20 * size);
  }
}

TEST_SUITE_END();
