#pragma once
/// What `splat warp` does, as a value: `splat reference` runs the same job with the supersample
/// filter, so a warp and its reference share one code path.

#include <string>

namespace splat {

struct WarpOptions {
  std::string input, output;
  std::string homography, corners, size;
  std::string mapping = "backward", filter = "jsinc", address = "border", colorspace = "auto";
  std::string normalization = "normalize";
  std::string splat_support = "footprint";
  int threads = 0;
  std::string stats_json;
  bool allow_horizon = false;  ///< render a map whose w changes sign inside the output
};

/// Runs the warp; returns the exit code. Errors are thrown (InputError, UsageError).
int run_warp(const WarpOptions& options);

}  // namespace splat
