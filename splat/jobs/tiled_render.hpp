#pragma once
/// A frame too large for memory, rendered window by window into one tiled OpenEXR file
/// (docs/cluster.md): splat.distributed.render_tiled(..., output="big.exr") and `python3 -m
/// splat.distributed render`. The file is opened from the request before any tile is rendered,
/// with the provenance and channels `splat render -o big.exr` gives the whole frame; each tile is
/// a window's render (its pixels the whole render's), written as it arrives.

#include <string>
#include <vector>

#include "core/image/io/tiled_exr.hpp"
#include "splat/jobs/render_job.hpp"
#include "splat/scene/scene_render.hpp"

namespace splat {

class TiledRenderFile {
 public:
  /// `request` without a window (the whole frame's); `output` an .exr path; tiles of `tile`.
  TiledRenderFile(const RenderRequest& request, const std::string& output, int tile);

  int width() const { return m_width; }
  int height() const { return m_height; }
  /// R, G, B, A, then the AOVs' channels (Z, N.X, N.Y, N.Z, weight, ...), as write_render names them.
  const std::vector<std::string>& channels() const { return m_writer.channels(); }
  /// The window rendered at (x0, y0), w x h pixels: planes[c] the values of channels()[c].
  void write_tile(int x0, int y0, int w, int h, const std::vector<const float*>& planes) {
    m_writer.write_tile(x0, y0, w, h, planes, m_output);
  }
  size_t tiles_left() const { return m_writer.tiles_left(); }
  /// Every tile in: the file moved into place.
  void finish() { m_writer.finish(); }

 private:
  TiledRenderFile(const RenderJob& job, const std::string& output, int tile);

  std::string m_output;
  int m_width = 0, m_height = 0;
  TiledExrWriter m_writer;
};

/// The filter a render of the job's scene with `options` applies, as its stats' "filter" says:
/// a Gaussian scene's screen-space filter, else the texture filter.
std::string acting_filter(const RenderJob& job, const SceneRenderOptions& options);

}  // namespace splat
