#pragma once
/// `splat warp`'s command line as a value: `splat reference IMAGE` runs the same job with the
/// supersample filter, so a warp and its reference share one code path.

#include <string>

#include "splat/jobs/warp_job.hpp"

namespace splat {

struct WarpCommand {
  WarpRequest request;  ///< every option but the ones below, as the job takes them
  std::string input, output, stats_json;
  std::string homography, corners, size;  ///< as typed: parsed into the request
};

/// Parses the typed options into the request, runs the job and writes its output.
int run_warp_command(const WarpCommand& command);

}  // namespace splat
