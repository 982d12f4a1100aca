#pragma once
/// A tiled OpenEXR file written a tile at a time, for frames larger than memory (docs/cluster.md):
/// the writer holds no pixels, each tile goes to the file as it comes, in any order, and the file
/// appears under its name only when every tile is in (a temporary beside it until then, removed
/// if the writer is dropped unfinished), so a failed or stopped render leaves nothing.

#include <memory>
#include <string>
#include <vector>

#include "core/image/io/file_options.hpp"

namespace splat {

class TiledExrWriter {
 public:
  /// A width x height image of float channels R, G, B, A and `extra` (names only: the values
  /// come with the tiles) in tiles of `tile` x `tile`, ZIP-compressed, carrying the options'
  /// metadata and matrices as write_image's EXR does. An InputError names `path`.
  TiledExrWriter(const std::string& path, int width, int height, int tile,
                 const std::vector<std::string>& extra, const WriteOptions& options);
  ~TiledExrWriter();
  TiledExrWriter(const TiledExrWriter&) = delete;
  TiledExrWriter& operator=(const TiledExrWriter&) = delete;

  /// The channels in the file's order (R, G, B, A, then the extra ones as given).
  const std::vector<std::string>& channels() const;
  int tile() const;
  /// The tile whose top-left pixel is (x0, y0), on the tile grid: planes[c] holds channel c's
  /// values of its w x h pixels row by row, w and h the tile's (narrower at the right and
  /// bottom edges). A usage error (naming `where`) for a tile off the grid, of the wrong size,
  /// or written twice.
  void write_tile(int x0, int y0, int w, int h, const std::vector<const float*>& planes,
                  const std::string& where);
  /// Tiles not yet written.
  size_t tiles_left() const;
  /// Every tile written: the file closed and moved to its name. A usage error otherwise.
  void finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> m;
};

}  // namespace splat
