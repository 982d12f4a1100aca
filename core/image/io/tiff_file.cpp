// TIFF through libtiff: strips of contiguous 8-bit, 16-bit or 32-bit float samples, gray or RGB,
// with or without alpha. Tiles, palettes, CMYK, YCbCr, separate planes and other bit depths
// are left to OpenImageIO.
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <mutex>

#include <tiffio.h>

#include "core/base/error.hpp"
#include "core/image/io/file_options.hpp"
#include "core/image/io/formats.hpp"

namespace splat {

namespace {

// libtiff reports through one global handler: the last message of this thread is kept.
thread_local std::string t_message;

void on_error(const char* module, const char* format, va_list args) {
  char text[512];
  std::vsnprintf(text, sizeof text, format, args);
  t_message = module ? fmt::format("{}: {}", module, text) : text;
}
void on_warning(const char*, const char*, va_list) {}

void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    TIFFSetErrorHandler(on_error);
    TIFFSetWarningHandler(on_warning);
  });
}

struct Tiff {
  TIFF* t = nullptr;
  ~Tiff() {
    if (t) TIFFClose(t);
  }
};

std::string last_message() {
  return t_message.empty() ? "truncated or damaged" : t_message;
}

}  // namespace

std::optional<FilePixels> read_tiff(const std::string& path) {
  install_handlers();
  t_message.clear();
  Tiff tif{TIFFOpen(path.c_str(), "r")};
  if (!tif.t) input_error(path, "cannot read image: TIFF: {}", last_message());
  uint32_t w = 0, h = 0;
  uint16_t spp = 1, bits = 1, format = SAMPLEFORMAT_UINT, photometric = 0, planar = PLANARCONFIG_CONTIG;
  TIFFGetField(tif.t, TIFFTAG_IMAGEWIDTH, &w);
  TIFFGetField(tif.t, TIFFTAG_IMAGELENGTH, &h);
  TIFFGetFieldDefaulted(tif.t, TIFFTAG_SAMPLESPERPIXEL, &spp);
  TIFFGetFieldDefaulted(tif.t, TIFFTAG_BITSPERSAMPLE, &bits);
  TIFFGetFieldDefaulted(tif.t, TIFFTAG_SAMPLEFORMAT, &format);
  TIFFGetFieldDefaulted(tif.t, TIFFTAG_PLANARCONFIG, &planar);
  if (!TIFFGetField(tif.t, TIFFTAG_PHOTOMETRIC, &photometric))
    input_error(path, "cannot read image: TIFF: no photometric interpretation");
  uint16_t n_extra = 0, *extra = nullptr;
  TIFFGetFieldDefaulted(tif.t, TIFFTAG_EXTRASAMPLES, &n_extra, &extra);

  const bool gray = photometric == PHOTOMETRIC_MINISBLACK && (spp == 1 || spp == 2);
  const bool rgb = photometric == PHOTOMETRIC_RGB && (spp == 3 || spp == 4);
  const bool samples_ok = (format == SAMPLEFORMAT_UINT && (bits == 8 || bits == 16)) ||
                          (format == SAMPLEFORMAT_IEEEFP && bits == 32);
  if (TIFFIsTiled(tif.t) || (!gray && !rgb) || !samples_ok || (planar != PLANARCONFIG_CONTIG && spp > 1))
    return std::nullopt;

  FilePixels out;
  out.width = static_cast<int>(w), out.height = static_cast<int>(h);
  if (w == 0 || h == 0) input_error(path, "image has no pixels");
  check_pixel_budget(path, w, h);
  check_claimed_size(path, w, h, spp * bits / 8, 3000);
  out.channels = spp;
  out.float_data = format == SAMPLEFORMAT_IEEEFP;
  // An alpha sample is premultiplied only when the file says so (EXTRASAMPLE_ASSOCALPHA).
  out.associated = !(spp == 2 || spp == 4) || (n_extra > 0 && extra[0] == EXTRASAMPLE_ASSOCALPHA);
  const size_t row_samples = static_cast<size_t>(w) * spp;
  const size_t samples = row_samples * h;
  std::vector<unsigned char> row(TIFFScanlineSize(tif.t));
  if (row.size() < row_samples * (bits / 8)) input_error(path, "cannot read image: TIFF: short scanlines");
  if (bits == 8)
    out.codes.resize(samples);
  else
    out.values.resize(samples);
  for (uint32_t y = 0; y < h; ++y) {
    if (TIFFReadScanline(tif.t, row.data(), y, 0) < 0)
      input_error(path, "cannot read image: TIFF: row {}: {}", y, last_message());
    if (bits == 8) {
      std::memcpy(&out.codes[y * row_samples], row.data(), row_samples);
    } else if (bits == 16) {
      constexpr float scale = 1.0f / 65535.0f;
      const auto* p = reinterpret_cast<const uint16_t*>(row.data());
      for (size_t i = 0; i < row_samples; ++i) out.values[y * row_samples + i] = p[i] * scale;
    } else {
      std::memcpy(&out.values[y * row_samples], row.data(), row_samples * sizeof(float));
    }
  }
  return out;
}

void write_tiff(const std::string& path, const std::string& tmp, const FileToWrite& file) {
  install_handlers();
  t_message.clear();
  Tiff tif{TIFFOpen(tmp.c_str(), "w")};
  if (!tif.t) input_error(path, "cannot write image: TIFF: {}", last_message());
  const int nc = file.channels();
  const int bytes = file.float_format ? 4 : 1;
  TIFFSetField(tif.t, TIFFTAG_IMAGEWIDTH, static_cast<uint32_t>(file.width));
  TIFFSetField(tif.t, TIFFTAG_IMAGELENGTH, static_cast<uint32_t>(file.height));
  TIFFSetField(tif.t, TIFFTAG_SAMPLESPERPIXEL, static_cast<uint16_t>(nc));
  TIFFSetField(tif.t, TIFFTAG_BITSPERSAMPLE, static_cast<uint16_t>(8 * bytes));
  TIFFSetField(tif.t, TIFFTAG_SAMPLEFORMAT, file.float_format ? SAMPLEFORMAT_IEEEFP : SAMPLEFORMAT_UINT);
  TIFFSetField(tif.t, TIFFTAG_PHOTOMETRIC,
               file.color_channels >= 3 ? PHOTOMETRIC_RGB : PHOTOMETRIC_MINISBLACK);
  TIFFSetField(tif.t, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
  TIFFSetField(tif.t, TIFFTAG_ORIENTATION, ORIENTATION_TOPLEFT);
  TIFFSetField(tif.t, TIFFTAG_COMPRESSION, COMPRESSION_ADOBE_DEFLATE);
  TIFFSetField(tif.t, TIFFTAG_PREDICTOR, file.float_format ? PREDICTOR_FLOATINGPOINT : PREDICTOR_HORIZONTAL);
  TIFFSetField(tif.t, TIFFTAG_ROWSPERSTRIP, TIFFDefaultStripSize(tif.t, 0));
  // Alpha as written by write_image: premultiplied in float files, straight in 8-bit ones; the
  // AOV channels after it are unspecified extra samples.
  const int first_extra = file.color_channels >= 3 ? 3 : 1;
  std::vector<uint16_t> extra(nc - first_extra, EXTRASAMPLE_UNSPECIFIED);
  if (file.color_channels == 2 || file.color_channels == 4)
    extra[0] = file.float_format ? EXTRASAMPLE_ASSOCALPHA : EXTRASAMPLE_UNASSALPHA;
  if (!extra.empty())
    TIFFSetField(tif.t, TIFFTAG_EXTRASAMPLES, static_cast<uint16_t>(extra.size()), extra.data());
  for (const auto& [k, v] : file.attributes()) {
    if (k == "Software") TIFFSetField(tif.t, TIFFTAG_SOFTWARE, v.c_str());
    if (k == "DateTime") TIFFSetField(tif.t, TIFFTAG_DATETIME, v.c_str());
  }
  const auto* data = static_cast<const unsigned char*>(file.data);
  const size_t row_bytes = static_cast<size_t>(file.width) * nc * bytes;
  std::vector<unsigned char> row(row_bytes);  // libtiff's predictor changes the row it is given
  for (int y = 0; y < file.height; ++y) {
    std::memcpy(row.data(), data + y * row_bytes, row_bytes);
    if (TIFFWriteScanline(tif.t, row.data(), static_cast<uint32_t>(y), 0) < 0)
      input_error(path, "cannot write image: TIFF: {}", last_message());
  }
  TIFF* t = tif.t;
  tif.t = nullptr;
  TIFFClose(t);
  if (!t_message.empty()) input_error(path, "cannot write image: TIFF: {}", t_message);
}

}  // namespace splat
