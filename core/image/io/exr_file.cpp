// OpenEXR: scanline files with ZIP compression, written with the attributes OpenImageIO wrote
// (so a file keeps its bytes), read for R, G, B, A or Y, A channels.
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfMatrixAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStdIO.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>
#include <OpenEXR/ImfTiledInputFile.h>
#include <OpenEXR/ImfVersion.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <mutex>
#include <thread>

#include "core/base/error.hpp"
#include "core/image/io/exr_header.hpp"
#include "core/image/io/file_options.hpp"
#include "core/image/io/formats.hpp"

namespace splat {

namespace {

// OpenEXR compresses and decompresses blocks of lines on a pool of threads (the bytes do not
// depend on how many).
void use_all_cores() {
  static std::once_flag once;
  std::call_once(once,
                 [] { Imf::setGlobalThreadCount(static_cast<int>(std::thread::hardware_concurrency())); });
}

// The colour channels FilePixels takes from an EXR, in its order; empty when it has neither
// R, G, B nor Y.
std::vector<std::string> color_channels(const Imf::ChannelList& list) {
  auto has = [&](const char* name) { return list.findChannel(name) != nullptr; };
  std::vector<std::string> names;
  if (has("R") && has("G") && has("B"))
    names = {"R", "G", "B"};
  else if (has("Y"))
    names = {"Y"};
  else
    return names;
  if (has("A")) names.push_back("A");
  return names;
}

// Refuses a header whose attributes claim more bytes than the file holds: OpenEXR allocates an
// attribute's value at its stated size before reading it, so a 277-byte file whose string
// attribute said 1.9 GB took 2 GB and 10 s to fail (found by fuzzing). The header is walked as
// the format lays it out: magic, version, then per part attributes of name and type (each
// ending in a zero byte, at most 255 bytes), a 4-byte size and the value; a part's list ends in
// an empty name, a multi-part file's parts in an empty header.
void check_attribute_sizes(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return;  // OpenEXR names the problem
  const std::streamoff file_size = in.tellg();
  in.seekg(4);
  uint32_t version = 0;
  if (!in.read(reinterpret_cast<char*>(&version), 4)) return;
  const bool multipart = version & 0x1000;
  auto read_name = [&](std::string& name) {
    name.clear();
    for (char c; in.get(c);) {
      if (c == 0) return true;
      if (name.size() == 255) return false;
      name += c;
    }
    return false;
  };
  std::string name, type;
  for (;;) {
    for (;;) {
      if (!read_name(name)) return;  // OpenEXR names the problem
      if (name.empty()) break;
      int32_t size = 0;
      if (!read_name(type) || !in.read(reinterpret_cast<char*>(&size), 4)) return;
      const std::streamoff left = file_size - in.tellg();
      if (size < 0 || size > left)
        input_error(path,
                    "cannot read image: OpenEXR header attribute '{}' ({}) claims {} bytes, the file has {} "
                    "left",
                    name, type, size, left);
      in.seekg(size, std::ios::cur);
    }
    if (!multipart) return;
    if (in.peek() == 0) return;  // the empty header that ends the parts
  }
}

}  // namespace

namespace {

// The first part's header, read after its attribute sizes are checked and before any pixel
// buffer is made.
Imf::Header read_header(const std::string& path) {
  check_attribute_sizes(path);
  Imf::StdIFStream stream(path.c_str());
  char magic_and_version[8];
  stream.read(magic_and_version, 8);
  if (!Imf::isImfMagic(magic_and_version))
    input_error(path, "cannot read image: OpenEXR: not an OpenEXR file");
  int version = 0;
  std::memcpy(&version, magic_and_version + 4, 4);
  Imf::Header header;
  header.readFrom(stream, version);
  return header;
}

// The most bytes of samples one byte of a file compressed this way can give back. Deflate (ZIP,
// ZIPS, PXR24 after its 32-to-24-bit step) stops at 1032 to 1; RLE at 128 bytes from 2; PIZ's
// Huffman codes a run of at most 255 values in 10 bits or more (about 400 to 1); B44 a 4x4 half
// block in 3 bytes or more; DWA deflates what its run-length step left (64 x 1032). Each is rounded up.
double max_compression_ratio(Imf::Compression c) {
  switch (c) {
    case Imf::NO_COMPRESSION:
      return 1.0;
    case Imf::RLE_COMPRESSION:
      return 64.0;
    case Imf::ZIPS_COMPRESSION:
    case Imf::ZIP_COMPRESSION:
      return 1100.0;
    case Imf::PXR24_COMPRESSION:
      return 1500.0;
    case Imf::PIZ_COMPRESSION:
      return 3000.0;
    case Imf::B44_COMPRESSION:
    case Imf::B44A_COMPRESSION:
      return 12.0;
    default:
      return 70000.0;
  }
}

// Bytes of samples a pixel of the data window holds, over every channel and its subsampling.
double bytes_per_pixel(const Imf::ChannelList& channels) {
  double bytes = 0.0;
  for (auto it = channels.begin(); it != channels.end(); ++it) {
    const Imf::Channel& c = it.channel();
    const double size = c.type == Imf::HALF ? 2.0 : 4.0;
    bytes += size / (static_cast<double>(std::max(c.xSampling, 1)) * std::max(c.ySampling, 1));
  }
  return bytes;
}

// The data window's size, checked from the header alone before OpenEXR opens the file (its
// InputFile allocates line buffers for the whole window as it opens): attribute sizes, the pixel
// budget, and samples no more than the file's compression could fit in its size.
std::pair<int, int> checked_size(const std::string& path) {
  const Imf::Header header = read_header(path);
  const Imath::Box2i window = header.dataWindow();
  const long long w = static_cast<long long>(window.max.x) - window.min.x + 1;
  const long long h = static_cast<long long>(window.max.y) - window.min.y + 1;
  if (w <= 0 || h <= 0) input_error(path, "image has no pixels");
  check_pixel_budget(path, w, h);
  check_claimed_size(path, w, h, bytes_per_pixel(header.channels()),
                     max_compression_ratio(header.compression()));
  return {static_cast<int>(w), static_cast<int>(h)};
}

// The channels `names` of the whole data window as floats, interleaved in their order.
std::vector<float> read_interleaved(Imf::InputFile& in, const std::vector<std::string>& names, int w, int h) {
  const Imath::Box2i window = in.header().dataWindow();
  const size_t nc = names.size();
  std::vector<float> values(static_cast<size_t>(w) * h * nc);
  // Pixel (x, y) of the data window lands at values[((y - y0) w + x - x0) nc + c]. Slice::Make
  // offsets the base by the window's origin in integers: a far window's base pointer would lie
  // outside the array, and forming it is undefined.
  const size_t xs = sizeof(float) * nc, ys = xs * w;
  Imf::FrameBuffer frame;
  for (size_t c = 0; c < nc; ++c)
    frame.insert(names[c], Imf::Slice::Make(Imf::FLOAT, values.data() + c, window, xs, ys));
  in.setFrameBuffer(frame);
  in.readPixels(window.min.y, window.max.y);
  return values;
}

// Runs `read` on the opened, checked file; OpenEXR's exceptions become an InputError naming it.
template <class F>
auto with_exr_file(const std::string& path, F&& read) {
  use_all_cores();
  try {
    const auto [w, h] = checked_size(path);
    Imf::InputFile in(path.c_str());
    // Every chunk present: the offset table checked against the file.
    if (!in.isComplete()) input_error(path, "cannot read image: OpenEXR: the file ends early (incomplete)");
    return read(in, w, h);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    input_error(path, "cannot read image: OpenEXR: {}", e.what());
  }
}

}  // namespace

std::optional<FilePixels> read_exr(const std::string& path) {
  return with_exr_file(path, [&](Imf::InputFile& in, int w, int h) -> std::optional<FilePixels> {
    const Imf::Header& header = in.header();
    const std::vector<std::string> names = color_channels(header.channels());
    if (names.empty()) return std::nullopt;
    for (const std::string& n : names)
      if (header.channels().findChannel(n)->type == Imf::UINT) return std::nullopt;
    FilePixels out;
    out.width = w, out.height = h;
    out.channels = static_cast<int>(names.size());
    out.float_data = true;
    out.values = read_interleaved(in, names, w, h);
    return out;
  });
}

ExrChannels read_exr_planes(const std::string& path) {
  return with_exr_file(path, [&](Imf::InputFile& in, int w, int h) {
    std::vector<std::string> names;
    for (auto it = in.header().channels().begin(); it != in.header().channels().end(); ++it)
      names.push_back(it.name());
    const std::vector<float> values = read_interleaved(in, names, w, h);
    ExrChannels planes{w, h, {}};
    for (size_t c = 0; c < names.size(); ++c) {
      NamedChannel& p = planes.channels.emplace_back(NamedChannel{names[c], {}});
      p.values.resize(static_cast<size_t>(w) * h);
      for (size_t i = 0; i < p.values.size(); ++i) p.values[i] = values[i * names.size() + c];
    }
    return planes;
  });
}

ExrChannels read_exr_window(const std::string& path, const PixelWindow& window) {
  use_all_cores();
  try {
    const Imf::Header header = read_header(path);
    const Imath::Box2i dw = header.dataWindow();
    const long long fw = static_cast<long long>(dw.max.x) - dw.min.x + 1,
                    fh = static_cast<long long>(dw.max.y) - dw.min.y + 1;
    if (fw <= 0 || fh <= 0) input_error(path, "image has no pixels");
    if (window.x0 < 0 || window.y0 < 0 || window.x1 > fw || window.y1 > fh)
      input_error(path, "window {},{},{},{} reaches outside the {}x{} image", window.x0, window.y0, window.x1,
                  window.y1, fw, fh);
    // The window's pixels are what is held, and what the budget counts; the file's claimed size
    // is still checked against its bytes.
    check_pixel_budget(path, window.width(), window.height());
    check_claimed_size(path, fw, fh, bytes_per_pixel(header.channels()),
                       max_compression_ratio(header.compression()));
    std::vector<std::string> names;
    for (auto it = header.channels().begin(); it != header.channels().end(); ++it) names.push_back(it.name());
    const size_t nc = names.size();
    // The pixels read: the window's tiles of a tiled file, its whole rows of a scanline file
    // (OpenEXR fills a frame buffer's every pixel of the tiles or rows it reads).
    const bool tiled = header.hasTileDescription();
    PixelWindow region{0, window.y0, static_cast<int>(fw), window.y1};
    if (tiled) {
      const Imf::TileDescription t = header.tileDescription();
      const int tw = static_cast<int>(t.xSize), th = static_cast<int>(t.ySize);
      region = {window.x0 / tw * tw, window.y0 / th * th,
                std::min(static_cast<int>(fw), (window.x1 + tw - 1) / tw * tw),
                std::min(static_cast<int>(fh), (window.y1 + th - 1) / th * th)};
    }
    std::vector<float> values(static_cast<size_t>(region.width()) * region.height() * nc);
    const Imath::Box2i box(Imath::V2i(dw.min.x + region.x0, dw.min.y + region.y0),
                           Imath::V2i(dw.min.x + region.x1 - 1, dw.min.y + region.y1 - 1));
    const size_t xs = sizeof(float) * nc, ys = xs * region.width();
    Imf::FrameBuffer frame;
    for (size_t c = 0; c < nc; ++c)
      frame.insert(names[c], Imf::Slice::Make(Imf::FLOAT, values.data() + c, box, xs, ys));
    if (tiled) {
      Imf::TiledInputFile in(path.c_str());
      if (!in.isComplete()) input_error(path, "cannot read image: OpenEXR: the file ends early (incomplete)");
      const Imf::TileDescription t = header.tileDescription();
      in.setFrameBuffer(frame);
      in.readTiles(region.x0 / static_cast<int>(t.xSize), (region.x1 - 1) / static_cast<int>(t.xSize),
                   region.y0 / static_cast<int>(t.ySize), (region.y1 - 1) / static_cast<int>(t.ySize));
    } else {
      Imf::InputFile in(path.c_str());
      if (!in.isComplete()) input_error(path, "cannot read image: OpenEXR: the file ends early (incomplete)");
      in.setFrameBuffer(frame);
      in.readPixels(box.min.y, box.max.y);
    }
    ExrChannels planes{window.width(), window.height(), {}};
    for (size_t c = 0; c < nc; ++c) {
      NamedChannel& p = planes.channels.emplace_back(NamedChannel{names[c], {}});
      p.values.resize(static_cast<size_t>(window.width()) * window.height());
      for (int y = 0; y < window.height(); ++y) {
        // Row y of the window: from its first pixel in the region read.
        const float* from =
            values.data() +
            (static_cast<size_t>(y + window.y0 - region.y0) * region.width() + (window.x0 - region.x0)) * nc;
        for (int x = 0; x < window.width(); ++x)
          p.values[static_cast<size_t>(y) * window.width() + x] = from[static_cast<size_t>(x) * nc + c];
      }
    }
    return planes;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    input_error(path, "cannot read image: OpenEXR: {}", e.what());
  }
}

std::optional<std::string> read_exr_attribute(const std::string& path, const std::string& name) {
  try {
    const Imf::Header header = read_header(path);
    const auto* a = header.findTypedAttribute<Imf::StringAttribute>(name);
    return a ? a->value() : std::string();
  } catch (const std::exception&) {
    return std::string();
  }
}

Imf::Header exr_header(const FileToWrite& file) {
  use_all_cores();
  Imf::Header header(file.width, file.height);
  header.compression() = Imf::ZIP_COMPRESSION;
  for (const std::string& n : file.channel_names()) header.channels().insert(n, Imf::Channel(Imf::FLOAT));
  // OpenImageIO's names: DateTime is OpenEXR's capDate, and its own oiio: hints stay out.
  bool dated = false;
  for (const auto& [k, v] : file.attributes()) {
    if (k.rfind("oiio:", 0) == 0) continue;
    dated |= k == "DateTime";
    header.insert(k == "DateTime" ? "capDate" : k, Imf::StringAttribute(v));
  }
  // A fixed time of writing keeps a render's file the same bytes on every run and thread count.
  if (!dated) header.insert("capDate", Imf::StringAttribute("1970:01:01 00:00:00"));
  for (const auto& [k, m] : file.options->matrices) {
    Imath::M44f matrix;
    for (int i = 0; i < 16; ++i) matrix[i / 4][i % 4] = m[i];
    header.insert(k, Imf::M44fAttribute(matrix));
  }
  return header;
}

void write_exr(const std::string& path, const std::string& tmp, const FileToWrite& file) {
  try {
    const Imf::Header header = exr_header(file);
    const std::vector<std::string> names = file.channel_names();
    const int nc = file.channels();
    const size_t xs = sizeof(float) * nc, ys = xs * file.width;
    char* base = static_cast<char*>(const_cast<void*>(file.data));
    Imf::FrameBuffer frame;
    for (int c = 0; c < nc; ++c)
      frame.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), xs, ys));
    Imf::OutputFile out(tmp.c_str(), header);
    out.setFrameBuffer(frame);
    out.writePixels(file.height);
  } catch (const std::exception& e) {
    input_error(path, "cannot write image: OpenEXR: {}", e.what());
  }
}

}  // namespace splat
