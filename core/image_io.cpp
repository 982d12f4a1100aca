#include "core/image_io.hpp"

#include <algorithm>
#include <filesystem>
#include <memory>

#include <OpenImageIO/imageio.h>
#include <tbb/parallel_for.h>

#include "core/color.hpp"
#include "core/error.hpp"
#include "core/files.hpp"

namespace splat {

namespace fs = std::filesystem;
namespace OIIO = OIIO_NAMESPACE;

ColorSpace parse_colorspace(const std::string& name, const std::string& where) {
  if (name == "auto") return ColorSpace::automatic;
  if (name == "linear") return ColorSpace::linear;
  if (name == "srgb") return ColorSpace::srgb;
  usage_error(where, "unknown colorspace '{}' (valid: auto, linear, srgb)", name);
}

namespace {

// OIIO's message, or a plain one where it gives none (a truncated file, say).
std::string reason(const std::string& oiio_error) {
  return oiio_error.empty() ? "truncated or not an image of a known format" : oiio_error;
}

}  // namespace

LoadedImage read_image(const std::string& path, ColorSpace colorspace) {
  require_readable_file(path);
  auto in = OIIO::ImageInput::open(path);
  if (!in) input_error(path, "cannot read image: {}", reason(OIIO::geterror()));
  const OIIO::ImageSpec& spec = in->spec();
  int nc = spec.nchannels;
  if (spec.width <= 0 || spec.height <= 0 || nc <= 0) input_error(path, "image has no pixels");
  if (static_cast<double>(spec.width) * spec.height > 1 << 28)
    input_error(path, "image of {}x{} is larger than the 268M-pixel budget", spec.width, spec.height);
  bool is_float = spec.format.basetype == OIIO::TypeDesc::FLOAT ||
                  spec.format.basetype == OIIO::TypeDesc::HALF ||
                  spec.format.basetype == OIIO::TypeDesc::DOUBLE;
  std::string declared = spec.get_string_attribute("oiio:ColorSpace");
  bool decode = colorspace == ColorSpace::srgb || (colorspace == ColorSpace::automatic && !is_float &&
                                                   declared != "Linear" && declared != "linear");

  LoadedImage out;
  out.channels = std::min(nc, 4);
  out.decoded_srgb = decode;
  out.image = Image(spec.width, spec.height, Image::Uninitialized{});
  // Only the first 4 channels are used; extra channels are ignored.
  auto convert = [&](const auto* raw, auto dec, auto alpha) {
    tbb::parallel_for(size_t(0), out.image.pixel_count(), [&](size_t i) {
      const auto* p = &raw[i * nc];
      Rgba& c = out.image.data()[i];
      if (nc <= 2) {
        c.r = c.g = c.b = dec(p[0]);
        c.a = nc == 2 ? alpha(p[1]) : 1.0f;
      } else {
        c.r = dec(p[0]), c.g = dec(p[1]), c.b = dec(p[2]);
        c.a = nc >= 4 ? alpha(p[3]) : 1.0f;
      }
    });
  };
  const size_t values = static_cast<size_t>(spec.width) * spec.height * nc;
  if (spec.format.basetype == OIIO::TypeDesc::UINT8) {
    // 8-bit: decode through a table of the 256 codes (exact, and 30x faster than pow).
    std::vector<unsigned char, HugePageAllocator<unsigned char>> raw(values);
    if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::UINT8, raw.data()))
      input_error(path, "cannot read image: {}", reason(in->geterror()));
    const float* table = srgb8_to_linear_table();
    convert(
        raw.data(), [&](unsigned char v) { return decode ? table[v] : v / 255.0f; },
        [](unsigned char v) { return v / 255.0f; });
  } else {
    std::vector<float> raw(values);
    if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, raw.data()))
      input_error(path, "cannot read image: {}", reason(in->geterror()));
    convert(
        raw.data(), [&](float v) { return decode ? srgb_to_linear(v) : v; }, [](float v) { return v; });
  }
  return out;
}

bool is_float_format(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  return ext == ".exr" || ext == ".hdr" || ext == ".tif" || ext == ".tiff" || ext == ".pfm";
}

namespace {

bool encodes_srgb(const WriteOptions& options, bool float_format) {
  return options.colorspace == ColorSpace::srgb ||
         (options.colorspace == ColorSpace::automatic && !float_format);
}

// One row of n pixels to 8-bit codes, encoded here (exactly) so that OIIO does no conversion of
// its own.
void encode8_row(const Rgba* src, int n, int channels, bool srgb, unsigned char* dst) {
  for (int x = 0; x < n; ++x, dst += channels) {
    const Rgba& c = src[x];
    auto enc = [&](float v) { return srgb ? linear_to_srgb8(v) : quantize8(v); };
    if (channels <= 2) {
      dst[0] = enc(c.r);
      if (channels == 2) dst[1] = quantize8(c.a);
    } else {
      dst[0] = enc(c.r), dst[1] = enc(c.g), dst[2] = enc(c.b);
      if (channels == 4) dst[3] = quantize8(c.a);
    }
  }
}

// The file: its spec (channel names, color space, compression, metadata), written to a temporary
// name beside `path` and renamed into place.
void write_raw(const std::string& path, int w, int h, int color_channels, bool float_format, bool srgb,
               const void* data, const WriteOptions& options) {
  const std::string tmp = temporary_path_beside(path);
  const int nc = color_channels + static_cast<int>(options.extra.size());
  OIIO::TypeDesc format = float_format ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8;
  OIIO::ImageSpec spec(w, h, nc, format);
  static const char* names[4][4] = {{"Y"}, {"Y", "A"}, {"R", "G", "B"}, {"R", "G", "B", "A"}};
  spec.channelnames.clear();
  for (int c = 0; c < color_channels; ++c) spec.channelnames.push_back(names[color_channels - 1][c]);
  for (const auto& e : options.extra) spec.channelnames.push_back(e.name);
  spec.alpha_channel = color_channels == 2 ? 1 : color_channels == 4 ? 3 : -1;
  spec.attribute("oiio:ColorSpace", srgb ? "sRGB" : "Linear");
  if (float_format) spec.attribute("compression", "zip");
  // zlib level 1 with libpng's Up row filter instead of level 6 with adaptive filtering (which
  // tries all five filters on every row): a 2048^2 PNG is written about 3x faster and comes out
  // within 2% of the default's size on the warp benchmark.
  spec.attribute("png:compressionLevel", 1);
  spec.attribute("png:filter", 0x20);  // PNG_FILTER_UP
  for (const auto& [k, v] : options.metadata) spec.attribute(k, v);
  for (const auto& [k, m] : options.matrices) {
    if (float_format) {
      spec.attribute(k, OIIO::TypeMatrix44, m.data());
    } else {
      std::string text;
      for (float v : m) text += fmt::format("{}{}", text.empty() ? "" : " ", v);
      spec.attribute(k, text);
    }
  }
  // OIIO's OpenEXR writer stamps the time of writing unless a DateTime is given; a fixed one
  // keeps output byte-identical across runs and thread counts (the render is what differs).
  if (float_format && spec.find_attribute("DateTime") == nullptr)
    spec.attribute("DateTime", "1970:01:01 00:00:00");

  auto out = OIIO::ImageOutput::create(path);
  if (!out) input_error(path, "cannot write this format: {}", OIIO::geterror());
  bool ok = out->open(tmp, spec) && out->write_image(format, data) && out->close();
  if (!ok) {
    std::string err = out->geterror();
    std::error_code ec;
    fs::remove(tmp, ec);
    input_error(path, "cannot write image: {}", err);
  }
  move_into_place(tmp, path);
}

}  // namespace

void write_image(const std::string& path, const Image& image, const WriteOptions& options) {
  const bool float_format = is_float_format(path);
  if (!float_format) {
    Image8 codes = make_image8(image.width(), image.height(), options);
    tbb::parallel_for(0, image.height(), [&](int y) {
      encode8_row(image.row(y), image.width(), codes.channels, encodes_srgb(options, false),
                  &codes.values[static_cast<size_t>(y) * image.width() * codes.channels]);
    });
    write_image8(path, codes, options);
    return;
  }
  const bool srgb = encodes_srgb(options, true);
  const int color_channels = std::clamp(options.channels, 1, 4);
  const int nc = color_channels + static_cast<int>(options.extra.size());
  std::vector<float> raw(image.pixel_count() * nc);
  tbb::parallel_for(size_t(0), image.pixel_count(), [&](size_t i) {
    const Rgba& c = image.data()[i];
    float* p = &raw[i * nc];
    auto enc = [&](float v) { return srgb ? linear_to_srgb(v) : v; };
    if (color_channels <= 2) {
      p[0] = enc(c.r);
      if (color_channels == 2) p[1] = c.a;
    } else {
      p[0] = enc(c.r), p[1] = enc(c.g), p[2] = enc(c.b);
      if (color_channels == 4) p[3] = c.a;
    }
    for (size_t e = 0; e < options.extra.size(); ++e) p[color_channels + e] = options.extra[e].values[i];
  });
  write_raw(path, image.width(), image.height(), color_channels, true, srgb, raw.data(), options);
}

Image8 make_image8(int width, int height, const WriteOptions& options) {
  Image8 r;
  r.width = width, r.height = height, r.channels = std::clamp(options.channels, 1, 4);
  r.values.resize(static_cast<size_t>(width) * height * r.channels);
  return r;
}

void encode8(const Image& pixels, int x0, int y0, Image8& out, const WriteOptions& options) {
  const bool srgb = encodes_srgb(options, false);
  for (int y = 0; y < pixels.height(); ++y)
    encode8_row(pixels.row(y), pixels.width(), out.channels, srgb,
                &out.values[(static_cast<size_t>(y0 + y) * out.width + x0) * out.channels]);
}

void write_image8(const std::string& path, const Image8& image, const WriteOptions& options) {
  if (is_float_format(path)) throw std::logic_error("8-bit codes need an integer format: " + path);
  if (!options.extra.empty()) throw std::logic_error("extra channels need a float format: " + path);
  write_raw(path, image.width, image.height, image.channels, false, encodes_srgb(options, false),
            image.values.data(), options);
}

std::string read_metadata(const std::string& path, const std::string& name) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) return "";
  const std::string value = in->spec().get_string_attribute(name);
  in->close();
  return value;
}

}  // namespace splat
