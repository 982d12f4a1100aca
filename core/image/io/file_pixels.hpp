#pragma once
/// What an image file holds, between the file's own library and read_image / write_image: the
/// samples as the file stores them (8-bit codes, or every other sample type as floats) and what
/// the file says about them.

#include <string>
#include <vector>

#include "core/base/huge_pages.hpp"

namespace splat {

struct WriteOptions;

struct FilePixels {
  int width = 0, height = 0;
  int channels = 0;         ///< 1 gray, 2 gray + alpha, 3 RGB, 4 RGBA (others are dropped)
  bool float_data = false;  ///< half, float or double samples: linear under `auto`
  bool associated = true;   ///< false: colour not multiplied by alpha (PNG, most TIFF), done on load
  std::string colorspace;   ///< what the file declares: "sRGB", "Linear" or ""
  std::vector<unsigned char, HugePageAllocator<unsigned char>> codes;  ///< 8-bit samples, or
  std::vector<float> values;  ///< every other sample type, integers scaled to [0, 1]
};

/// One file to write: interleaved samples (8-bit codes or floats: the colour channels, then one
/// channel per WriteOptions::extra), already encoded as they are to be stored.
struct FileToWrite {
  int width = 0, height = 0;
  int color_channels = 0;  ///< 1..4 as FilePixels::channels
  bool float_format = false;
  bool srgb = false;  ///< the samples are sRGB codes (else linear)
  const void* data = nullptr;
  const WriteOptions* options = nullptr;

  int channels() const;
  /// "Y", "Y A", "R G B" or "R G B A", then the extra channels' names.
  std::vector<std::string> channel_names() const;
  /// The file's string attributes in order: "oiio:ColorSpace" ("sRGB" or "Linear") first, then
  /// WriteOptions::metadata, a repeated name replacing the earlier value in its place (as
  /// OpenImageIO's ImageSpec::attribute does, so files keep their bytes).
  std::vector<std::pair<std::string, std::string>> attributes() const;
  /// A 4x4 matrix as text: its 16 numbers, shortest round-trip form, space separated.
  static std::string matrix_text(const float* m);
};

}  // namespace splat
