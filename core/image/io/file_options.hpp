#pragma once
/// The values that say how an image file is read and written (read_image, write_image in
/// core/image/image_io.hpp), below the readers and writers of io/ that take them.

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace splat {

/// How values are stored: `automatic` and `srgb` as image_io.hpp says; `linear` as they are,
/// labelled linear; `display` as they are, labelled sRGB: values that are display codes already
/// (a Gaussian splat render's, which 3DGS composites in display space), written by splat alone.
enum class ColorSpace { automatic, linear, srgb, display };
ColorSpace parse_colorspace(const std::string& name, const std::string& where);

/// An extra float channel (an AOV) for EXR output, e.g. "weight" or "N.X".
struct NamedChannel {
  std::string name;
  std::vector<float> values;  ///< width * height values
};

struct WriteOptions {
  int channels = 4;  ///< 1..4 channels of the RGBA image to write (1 = gray from R)
  ColorSpace colorspace = ColorSpace::automatic;
  std::vector<NamedChannel> extra;  ///< only float formats (EXR) can hold these
  std::vector<std::pair<std::string, std::string>> metadata;
  /// 4x4 matrices, row-major as stored: EXR attributes of type m44f (OpenEXR's worldToCamera and
  /// worldToNDC, say); elsewhere text of 16 numbers.
  std::vector<std::pair<std::string, std::array<float, 16>>> matrices;
};

/// Every channel of an EXR file by its name, in the file's (alphabetical) order.
struct ExrChannels {
  int width = 0, height = 0;
  std::vector<NamedChannel> channels;
};

}  // namespace splat
