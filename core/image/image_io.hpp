#pragma once
/// Image files: PNG, JPEG, TIFF and EXR through their own libraries (core/image/io/), every other
/// format OpenImageIO reads or writes through its module, loaded only then (core/image/io/oiio_module.hpp).
///
/// Alpha: images in memory hold premultiplied (associated) colour, as filters need. Files that
/// store straight alpha (PNG, 8-bit TIFF) are multiplied on load and divided on writing, in
/// linear light.
///
/// Color: `auto` decodes integer-format files (8- and 16-bit PNG, JPEG, TIFF) from sRGB to linear
/// on load and encodes integer-format output back; float formats (EXR, float TIFF) are linear.
/// `linear` takes stored values as they are; `srgb` forces decoding and encoding.
/// Writing goes to a temporary file in the destination folder, renamed into place on success,
/// so no half-written file is ever left behind.

#include <array>
#include <string>
#include <vector>

#include "core/base/huge_pages.hpp"
#include "core/image/image.hpp"
#include "core/image/io/file_options.hpp"

namespace splat {

struct LoadedImage {
  Image image;       ///< linear RGBA (gray is replicated to RGB; missing alpha is 1)
  int channels = 4;  ///< channels stored in the file (1 gray, 2 gray+alpha, 3 RGB, 4 RGBA)
  bool decoded_srgb = false;
};

LoadedImage read_image(const std::string& path, ColorSpace colorspace);

/// Every channel of an EXR file by its name, in the file's (alphabetical) order: what tests and
/// the Python module compare renders with, channel by channel. An InputError names the file.
ExrChannels read_exr_channels(const std::string& path);
/// The pixels of `window` alone, read from the tiles that meet it (window empty: the whole file).
ExrChannels read_exr_channels(const std::string& path, const PixelWindow& window);

/// A file's string metadata attribute `name`, "" where it has none (or cannot be opened).
std::string read_metadata(const std::string& path, const std::string& name);

/// True if the format chosen by the file name stores floats (no sRGB encoding under `auto`).
bool is_float_format(const std::string& path);

void write_image(const std::string& path, const Image& image, const WriteOptions& options);

/// True if `path`'s extension names a format splat can write (asking OpenImageIO's module only
/// for formats other than PNG, JPEG, TIFF and EXR).
bool can_write_image(const std::string& path);

/// The channels of `channels` (1..4) that `path`'s format stores: a JPEG drops alpha.
int stored_channels(const std::string& path, int channels);

/// 8-bit codes as an integer format stores them: `channels` interleaved, rows top down. A job
/// that makes its output tile by tile encodes each tile into one of these (encode8) and writes it
/// (write_image8), so the float image of the whole output is never held.
struct Image8 {
  int width = 0, height = 0, channels = 0;
  std::vector<unsigned char, HugePageAllocator<unsigned char>> values;
};
/// A width x height Image8 of options.channels (1..4) channels.
Image8 make_image8(int width, int height, const WriteOptions& options);
/// `pixels` encoded into `out` with its top-left at (x0, y0), exactly as write_image encodes an
/// image for an integer format: sRGB codes under `auto` and `srgb`, else quantized.
void encode8(const Image& pixels, int x0, int y0, Image8& out, const WriteOptions& options);
/// write_image for codes already encoded; `path` must name an integer format.
void write_image8(const std::string& path, const Image8& image, const WriteOptions& options);

}  // namespace splat
