// Compiled into splat_core and into the OpenImageIO module (which links no splat library).
#include "core/image/io/file_pixels.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "core/image/io/file_options.hpp"

namespace splat {

int FileToWrite::channels() const {
  return color_channels + static_cast<int>(options->extra.size());
}

std::vector<std::string> FileToWrite::channel_names() const {
  static const char* names[4][4] = {{"Y"}, {"Y", "A"}, {"R", "G", "B"}, {"R", "G", "B", "A"}};
  std::vector<std::string> out(names[color_channels - 1], names[color_channels - 1] + color_channels);
  for (const NamedChannel& e : options->extra) out.push_back(e.name);
  return out;
}

std::vector<std::pair<std::string, std::string>> FileToWrite::attributes() const {
  std::vector<std::pair<std::string, std::string>> out{{"oiio:ColorSpace", srgb ? "sRGB" : "Linear"}};
  for (const auto& kv : options->metadata) {
    auto same = std::find_if(out.begin(), out.end(), [&](const auto& a) { return a.first == kv.first; });
    if (same != out.end())
      same->second = kv.second;
    else
      out.push_back(kv);
  }
  return out;
}

std::string FileToWrite::matrix_text(const float* m) {
  std::string text;
  for (int i = 0; i < 16; ++i) text += fmt::format("{}{}", i ? " " : "", m[i]);
  return text;
}

}  // namespace splat
