#include "core/image/image_io.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include <tbb/parallel_for.h>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/image/color.hpp"
#include "core/image/io/formats.hpp"
#include "core/image/io/oiio_module.hpp"

namespace splat {

namespace fs = std::filesystem;

ColorSpace parse_colorspace(const std::string& name, const std::string& where) {
  if (name == "auto") return ColorSpace::automatic;
  if (name == "linear") return ColorSpace::linear;
  if (name == "srgb") return ColorSpace::srgb;
  usage_error(where, "unknown colorspace '{}' (valid: auto, linear, srgb)", name);
}

void check_pixel_budget(const std::string& path, long long width, long long height) {
  if (static_cast<double>(width) * height > 1 << 28)
    input_error(path, "image of {}x{} is larger than the 268M-pixel budget", width, height);
}

void check_claimed_size(const std::string& path, long long width, long long height, double bytes_per_pixel,
                        double ratio) {
  std::error_code ec;
  const double file = static_cast<double>(fs::file_size(path, ec));
  const double claimed = static_cast<double>(width) * height * bytes_per_pixel;
  if (!ec && claimed > ratio * file + (1 << 20))
    input_error(
        path, "the header claims {}x{} pixels, more than a file of {} bytes can hold (truncated or damaged)",
        width, height, static_cast<long long>(file));
}

namespace {

FilePixels read_file(const std::string& path) {
  std::optional<FilePixels> pixels;
  switch (format_of_content(path)) {
    case FileFormat::png:
      pixels = read_png(path);
      break;
    case FileFormat::jpeg:
      pixels = read_jpeg(path);
      break;
    case FileFormat::tiff:
      pixels = read_tiff(path);
      break;
    case FileFormat::exr:
      pixels = read_exr(path);
      break;
    case FileFormat::other:
      break;
  }
  if (pixels) return std::move(*pixels);
  FilePixels out;
  std::string error;
  if (!oiio::module(path).read(path, out, error)) input_error(path, "{}", error);
  return out;
}

}  // namespace

LoadedImage read_image(const std::string& path, ColorSpace colorspace) {
  require_readable_file(path);
  const FilePixels file = read_file(path);
  const int nc = file.channels;
  const std::string& declared = file.colorspace;
  bool decode = colorspace == ColorSpace::srgb || (colorspace == ColorSpace::automatic && !file.float_data &&
                                                   declared != "Linear" && declared != "linear");
  // Straight alpha is multiplied in after decoding, in linear light, so that every filter
  // averages premultiplied colour.
  const bool premultiply = !file.associated && (nc == 2 || nc == 4);

  LoadedImage out;
  out.channels = nc;
  out.decoded_srgb = decode;
  out.image = Image(file.width, file.height, Image::Uninitialized{});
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
      if (premultiply) c.r *= c.a, c.g *= c.a, c.b *= c.a;
    });
  };
  if (!file.codes.empty()) {
    // 8-bit: decode through a table of the 256 codes (exact, and 30x faster than pow).
    const float* table = srgb8_to_linear_table();
    convert(
        file.codes.data(), [&](unsigned char v) { return decode ? table[v] : v / 255.0f; },
        [](unsigned char v) { return v / 255.0f; });
  } else {
    convert(
        file.values.data(), [&](float v) { return decode ? srgb_to_linear(v) : v; },
        [](float v) { return v; });
  }
  return out;
}

bool is_float_format(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  return ext == ".exr" || ext == ".hdr" || ext == ".tif" || ext == ".tiff" || ext == ".pfm";
}

namespace {

// Whether values are sRGB-encoded on writing (the transfer applied).
bool encodes_srgb(const WriteOptions& options, bool float_format) {
  return options.colorspace == ColorSpace::srgb ||
         (options.colorspace == ColorSpace::automatic && !float_format);
}

// Whether the file says its samples are sRGB: encoded so, or display values stored as they are.
bool labels_srgb(const WriteOptions& options, bool float_format) {
  return encodes_srgb(options, float_format) || options.colorspace == ColorSpace::display;
}

// One row of n pixels to 8-bit codes. Integer files store straight (unassociated) alpha, as PNG
// requires: colour is divided by alpha in linear light before it is encoded.
void encode8_row(const Rgba* src, int n, int channels, bool srgb, unsigned char* dst) {
  for (int x = 0; x < n; ++x, dst += channels) {
    const Rgba& c = src[x];
    const bool alpha = channels == 2 || channels == 4;
    const float unassociate = alpha && c.a > 0 && c.a != 1 ? 1.0f / c.a : 1.0f;
    auto enc = [&](float v) {
      v *= unassociate;
      return srgb ? linear_to_srgb8(v) : quantize8(v);
    };
    if (channels <= 2) {
      dst[0] = enc(c.r);
      if (channels == 2) dst[1] = quantize8(c.a);
    } else {
      dst[0] = enc(c.r), dst[1] = enc(c.g), dst[2] = enc(c.b);
      if (channels == 4) dst[3] = quantize8(c.a);
    }
  }
}

// The file, written to a temporary name beside `path` and renamed into place.
void write_raw(const std::string& path, int w, int h, int color_channels, bool float_format, bool srgb,
               const void* data, const WriteOptions& options) {
  FileToWrite file;
  file.width = w, file.height = h, file.color_channels = color_channels;
  file.float_format = float_format, file.srgb = srgb;
  file.data = data, file.options = &options;
  const std::string tmp = temporary_path_beside(path);
  try {
    switch (format_of_name(path)) {
      case FileFormat::png:
        write_png(path, tmp, file);
        break;
      case FileFormat::jpeg:
        write_jpeg(path, tmp, file);
        break;
      case FileFormat::tiff:
        write_tiff(path, tmp, file);
        break;
      case FileFormat::exr:
        write_exr(path, tmp, file);
        break;
      case FileFormat::other: {
        std::string error;
        if (!oiio::module(path).write(path, tmp, file, error)) input_error(path, "{}", error);
      }
    }
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  move_into_place(tmp, path);
}

}  // namespace

int stored_channels(const std::string& path, int channels) {
  channels = std::clamp(channels, 1, 4);
  if (format_of_name(path) == FileFormat::jpeg) return channels >= 3 ? 3 : 1;
  return channels;
}

void write_image(const std::string& path, const Image& image, const WriteOptions& options) {
  const bool float_format = is_float_format(path);
  if (!float_format) {
    WriteOptions stored = options;
    stored.channels = stored_channels(path, options.channels);
    Image8 codes = make_image8(image.width(), image.height(), stored);
    tbb::parallel_for(0, image.height(), [&](int y) {
      encode8_row(image.row(y), image.width(), codes.channels, encodes_srgb(options, false),
                  &codes.values[static_cast<size_t>(y) * image.width() * codes.channels]);
    });
    write_image8(path, codes, stored);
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
  write_raw(path, image.width(), image.height(), color_channels, true, labels_srgb(options, true), raw.data(),
            options);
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
  if (stored_channels(path, image.channels) != image.channels)
    throw std::logic_error("this format has no alpha channel: " + path);
  write_raw(path, image.width, image.height, image.channels, false, labels_srgb(options, false),
            image.values.data(), options);
}

ExrChannels read_exr_channels(const std::string& path) {
  require_readable_file(path);
  if (format_of_content(path) != FileFormat::exr) input_error(path, "is not an OpenEXR file");
  return read_exr_planes(path);
}

ExrChannels read_exr_channels(const std::string& path, const PixelWindow& window) {
  if (window.empty()) return read_exr_channels(path);
  require_readable_file(path);
  if (format_of_content(path) != FileFormat::exr) input_error(path, "is not an OpenEXR file");
  return read_exr_window(path, window);
}

std::string read_metadata(const std::string& path, const std::string& name) {
  std::optional<std::string> value;
  switch (format_of_content(path)) {
    case FileFormat::png:
      value = read_png_text(path, name);
      break;
    case FileFormat::exr:
      value = read_exr_attribute(path, name);
      break;
    case FileFormat::jpeg:
    case FileFormat::tiff:
      return "";  // they keep none of splat's attributes
    case FileFormat::other:
      break;
  }
  return value ? *value : oiio::module(path).metadata(path, name);
}

bool can_write_image(const std::string& path) {
  return format_of_name(path) != FileFormat::other || oiio::module(path).can_write(path);
}

FileFormat format_of_name(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  if (ext == ".png") return FileFormat::png;
  if (ext == ".jpg" || ext == ".jpeg" || ext == ".jpe") return FileFormat::jpeg;
  if (ext == ".tif" || ext == ".tiff") return FileFormat::tiff;
  if (ext == ".exr") return FileFormat::exr;
  return FileFormat::other;
}

FileFormat format_of_content(const std::string& path) {
  unsigned char b[8] = {};
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(b), sizeof b);
  if (in.gcount() < 4) return FileFormat::other;
  if (std::memcmp(b, "\x89PNG\r\n\x1a\n", 8) == 0) return FileFormat::png;
  if (b[0] == 0xFF && b[1] == 0xD8 && b[2] == 0xFF) return FileFormat::jpeg;
  if (std::memcmp(b, "II*\0", 4) == 0 || std::memcmp(b, "MM\0*", 4) == 0) return FileFormat::tiff;
  if (b[0] == 0x76 && b[1] == 0x2F && b[2] == 0x31 && b[3] == 0x01) return FileFormat::exr;
  return FileFormat::other;
}

}  // namespace splat
