#pragma once
/// A render as a request (docs/design.md section 9; docs/api.md): the scene read once, rendered
/// by its mapping or the request's, and written with its provenance, AOVs and stats. `splat
/// render`, `splat batch` and Python's splat.render are adapters over these two calls.
///
/// Output: EXR is linear float with R, G, B, A (coverage) and the requested AOVs as channels Z
/// and N.X, N.Y, N.Z, weight, ...; PNG is the sRGB colour, and each requested AOV goes to
/// OUT.<aov>.png in false colour with its value range in the file's metadata ("splat:range").

#include <string>
#include <vector>

#include "core/image/io/file_options.hpp"
#include "splat/jobs/caller.hpp"
#include "splat/jobs/scene_request.hpp"
#include "splat/scene/scene_render.hpp"

namespace splat {

struct RenderRequest {
  SceneRequest scene;
  std::string mapping;            ///< backward or forward; empty: the scene's render.mapping
  std::string filter;             ///< a filter SPEC; empty: the scene's render.filter
  std::string gaussian_filter;    ///< a Gaussian scene's filter SPEC; empty: its render.gaussian_filter
  std::vector<std::string> aovs;  ///< depth, normal, alpha; forward also weight, leakage, count, guarded
  std::string window;             ///< "x0,y0,x1,y1": those pixels alone; empty: the whole image
  int threads = 0;                ///< 0: all cores
  bool quiet = false;             ///< no progress line
  Caller caller = Caller::command_line;
};

struct RenderJob {
  SceneSource source;
  Scene scene;                    ///< as rendered: the request's mapping applied
  std::vector<std::string> aovs;  ///< checked
  SceneRender render;
};

/// A UsageError before any work when `output` names no format splat writes.
void check_render_output(const std::string& output, Caller caller);

RenderJob run_render(const RenderRequest& request);

/// run_render's first half: the scene read, the request checked, the options it renders with
/// set; job.render is left empty.
RenderJob start_render(const RenderRequest& request, SceneRenderOptions& options);

/// What a render's file carries (docs/cli.md, "What a render's file says"): its provenance from
/// the job's scene and stats ("filter", and "window" where one was rendered), and the colour
/// space; 4 channels for a float format (`exr`), else 3. The AOVs are the caller's.
WriteOptions render_write_options(const RenderJob& job, bool exr);

/// Writes the render to `output` with its provenance (docs/cli.md, "What a render's file says")
/// and its AOVs, unless `output` is empty, and its stats to `stats_json` unless that is empty.
/// Adds the write time, the scene and the output to the job's stats.
void write_render(RenderJob& job, const std::string& output, const std::string& stats_json);

}  // namespace splat
