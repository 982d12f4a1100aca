// A tiled OpenEXR file written tile by tile (core/image/io/tiled_exr.hpp), through OpenEXR's
// TiledOutputFile with tiles in any order (RANDOM_Y), so a driver writes tiles as workers finish.
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfTiledOutputFile.h>

#include <filesystem>
#include <mutex>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/image/io/exr_header.hpp"
#include "core/image/io/tiled_exr.hpp"

namespace splat {

struct TiledExrWriter::Impl {
  std::string path, tmp;
  int width = 0, height = 0, tile = 0, tiles_x = 0, tiles_y = 0;
  std::vector<std::string> channels;
  std::vector<uint8_t> written;
  size_t left = 0;
  std::unique_ptr<Imf::TiledOutputFile> file;
  std::mutex mutex;  // one tile at a time into the file
};

TiledExrWriter::TiledExrWriter(const std::string& path, int width, int height, int tile,
                               const std::vector<std::string>& extra, const WriteOptions& options)
    : m(std::make_unique<Impl>()) {
  if (width < 1 || height < 1) usage_error(path, "a tiled image of {}x{} holds no pixel", width, height);
  if (tile < 1) usage_error(path, "tiles of {} pixels: give a positive tile size", tile);
  m->path = path, m->width = width, m->height = height, m->tile = tile;
  m->tiles_x = (width + tile - 1) / tile, m->tiles_y = (height + tile - 1) / tile;
  m->written.assign(static_cast<size_t>(m->tiles_x) * m->tiles_y, 0);
  m->left = m->written.size();
  WriteOptions wo = options;
  wo.extra.clear();
  for (const std::string& n : extra) wo.extra.push_back({n, {}});
  FileToWrite file;
  file.width = width, file.height = height, file.color_channels = 4, file.float_format = true;
  file.options = &wo;
  m->channels = file.channel_names();
  m->tmp = temporary_path_beside(path);
  try {
    Imf::Header header = exr_header(file);
    header.setTileDescription(Imf::TileDescription(tile, tile, Imf::ONE_LEVEL));
    header.lineOrder() = Imf::RANDOM_Y;
    m->file = std::make_unique<Imf::TiledOutputFile>(m->tmp.c_str(), header);
  } catch (const std::exception& e) {
    std::error_code ec;
    std::filesystem::remove(m->tmp, ec);
    input_error(path, "cannot write image: OpenEXR: {}", e.what());
  }
}

TiledExrWriter::~TiledExrWriter() {
  if (!m->file) return;
  m->file.reset();
  std::error_code ec;
  std::filesystem::remove(m->tmp, ec);  // unfinished: nothing half-written stays
}

const std::vector<std::string>& TiledExrWriter::channels() const {
  return m->channels;
}

int TiledExrWriter::tile() const {
  return m->tile;
}

size_t TiledExrWriter::tiles_left() const {
  return m->left;
}

void TiledExrWriter::write_tile(int x0, int y0, int w, int h, const std::vector<const float*>& planes,
                                const std::string& where) {
  const int t = m->tile;
  if (x0 < 0 || y0 < 0 || x0 >= m->width || y0 >= m->height || x0 % t != 0 || y0 % t != 0)
    usage_error(where, "tile at ({}, {}) is not on the {}-pixel grid of the {}x{} image", x0, y0, t, m->width,
                m->height);
  if (w != std::min(t, m->width - x0) || h != std::min(t, m->height - y0))
    usage_error(where, "tile at ({}, {}) is {}x{}; the file's tile there is {}x{}", x0, y0, w, h,
                std::min(t, m->width - x0), std::min(t, m->height - y0));
  if (planes.size() != m->channels.size())
    usage_error(where, "a tile of {} channels; the file has {}", planes.size(), m->channels.size());
  if (!m->file) usage_error(where, "the file is finished");
  std::lock_guard lock(m->mutex);
  const int tx = x0 / t, ty = y0 / t;
  uint8_t& done = m->written[static_cast<size_t>(ty) * m->tiles_x + tx];
  if (done) usage_error(where, "tile at ({}, {}) is written twice", x0, y0);
  try {
    // Each plane is the tile's own w x h values: its slice is placed at the tile's pixels.
    const Imath::Box2i box(Imath::V2i(x0, y0), Imath::V2i(x0 + w - 1, y0 + h - 1));
    Imf::FrameBuffer frame;
    for (size_t c = 0; c < planes.size(); ++c)
      frame.insert(m->channels[c],
                   Imf::Slice::Make(Imf::FLOAT, planes[c], box, sizeof(float), sizeof(float) * w));
    m->file->setFrameBuffer(frame);
    m->file->writeTile(tx, ty);
  } catch (const std::exception& e) {
    input_error(m->path, "cannot write image: OpenEXR: {}", e.what());
  }
  done = 1;
  --m->left;
}

void TiledExrWriter::finish() {
  if (!m->file) return;
  if (m->left > 0) usage_error(m->path, "{} of its {} tiles are not written", m->left, m->written.size());
  try {
    m->file.reset();
  } catch (const std::exception& e) {
    std::error_code ec;
    std::filesystem::remove(m->tmp, ec);
    input_error(m->path, "cannot write image: OpenEXR: {}", e.what());
  }
  move_into_place(m->tmp, m->path);
}

}  // namespace splat
