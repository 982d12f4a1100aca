#pragma once
/// A warp as a request: an image (a file, or an array from Python) warped by a homography that
/// maps output pixel positions to input positions (paper Eq. 1, destination to source; centres at
/// +1/2, y down), by either mapping. `splat warp`, `splat reference IMAGE` (the same job with the
/// supersample filter) and Python's splat.warp are adapters over it.

#include <memory>
#include <string>
#include <vector>

#include "core/filters/filter.hpp"
#include "core/geometry/homography.hpp"
#include "core/image/image_io.hpp"
#include "core/texture/texture.hpp"
#include "splat/jobs/caller.hpp"
#include "splat/render/warp.hpp"

namespace splat {

struct WarpRequest {
  std::string input;               ///< the image file; or, when empty,
  Image image;                     ///< the image in memory: linear RGBA, premultiplied
  int channels = 4;                ///< the channels the input holds (1 gray, 2 gray + alpha, 3 RGB, 4 RGBA)
  std::vector<double> homography;  ///< h11 .. h33, output -> input; or
  std::vector<double> corners;     ///< x, y where the input's TL, TR, BR, BL corners land
  int width = 0, height = 0;       ///< the output's size; 0: the input's
  std::string mapping = "backward", filter = "jsinc", address = "border";
  std::string colorspace = "auto";  ///< how a file's values are decoded (an array is linear)
  std::string normalization = "normalize", splat_support = "footprint";  ///< forward
  int threads = 0;
  bool allow_horizon = false;  ///< render a map whose w changes sign inside the output
  Caller caller = Caller::command_line;
};

/// A warp read and checked: its texture with the filter prepared on it (the filter may hold on
/// to the texture, so a job stays where it was made).
class WarpJob {
 public:
  explicit WarpJob(WarpRequest request);
  WarpJob(const WarpJob&) = delete;
  WarpJob& operator=(const WarpJob&) = delete;

  /// The warped image in memory (linear, premultiplied), with its channels as the input's.
  WarpOutput run() const;
  /// Runs and writes `output` (its metadata: the filter and the homography); the stats to
  /// `stats_json` unless it is empty. A backward warp to an 8-bit format encodes each tile as
  /// it is filtered, so the float image of the output is never held.
  void write(const std::string& output, const std::string& stats_json) const;

  int channels() const { return m_channels; }

 private:
  WarpRequest m_request;
  Homography m_h;
  Texture m_texture;
  std::unique_ptr<Filter> m_filter;
  WarpSettings m_settings;
  int m_channels = 4;
  bool m_decoded_srgb = false;
  ColorSpace m_colorspace = ColorSpace::automatic;
  double m_load_seconds = 0;
};

/// UsageErrors before any work: `output` names no format splat writes, `stats_json` is not .json.
void check_warp_output(const std::string& output, const std::string& stats_json);

}  // namespace splat
