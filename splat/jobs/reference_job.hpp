#pragma once
/// A scene's supersampled reference as a request (reference.hpp; docs/design.md section 7): the
/// scene read once, each pixel integrated by N x N strata, written with the reconstruction and
/// pixel filter in its metadata ("splat:reference") and the pixels where N x N samples are fewer
/// than the texels a pixel covers as a map (EXR channel "undersampled", or OUT.undersampled.png).
/// `splat reference SCENE` and Python's splat.reference are adapters over it; the reference of
/// a warp is the warp job with the supersample filter (warp_job.hpp).

#include <string>

#include "splat/jobs/caller.hpp"
#include "splat/jobs/scene_request.hpp"
#include "splat/reference/reference.hpp"

namespace splat {

struct ReferenceRequest {
  SceneRequest scene;
  int spp = 16;                       ///< N: N x N strata per pixel
  std::string pixel = "gaussian";     ///< pixel filter: gaussian (sigma 1/2 px), lanczos3, box
  std::string recon = "catmull-rom";  ///< texture reconstruction: catmull-rom, lanczos4
  std::string window;                 ///< "x0,y0,x1,y1": those pixels alone; empty: the whole image
  int threads = 0;
  bool quiet = false;
  Caller caller = Caller::command_line;
};

struct ReferenceJob {
  SceneSource source;
  int spp = 16;
  ReferenceRender render;
};

ReferenceJob run_reference(const ReferenceRequest& request);

/// True if `input` is a scene (a .json file, or a model file splat renders as a scene), whose
/// reference run_reference renders; else it is an image whose warp's reference is asked for.
bool is_scene_input(const std::string& input);

/// The filter SPEC of a warp's reference, the request's strata and filters: the warp job with
/// it is the reference of an image's warp. The pixel filter and the reconstruction are checked
/// (a UsageError naming the request's option) as run_reference checks them.
std::string reference_warp_filter(const ReferenceRequest& request);

/// Writes the reference to `output` (EXR: R, G, B, A, Z, undersampled; else the colour and
/// OUT.undersampled.png) unless `output` is empty, and its stats to `stats_json` unless that is
/// empty.
void write_reference(ReferenceJob& job, const std::string& output, const std::string& stats_json);

}  // namespace splat
