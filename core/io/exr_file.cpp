// OpenEXR: scanline files with ZIP compression, written with the attributes OpenImageIO wrote
// (so a file keeps its bytes), read for R, G, B, A or Y, A channels.
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfMatrixAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>

#include <mutex>
#include <thread>

#include "core/error.hpp"
#include "core/image_io.hpp"
#include "core/io/formats.hpp"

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

}  // namespace

std::optional<FilePixels> read_exr(const std::string& path) {
  use_all_cores();
  try {
    Imf::InputFile in(path.c_str());
    const Imf::Header& header = in.header();
    const Imath::Box2i window = header.dataWindow();
    const long long w = static_cast<long long>(window.max.x) - window.min.x + 1;
    const long long h = static_cast<long long>(window.max.y) - window.min.y + 1;
    if (w <= 0 || h <= 0) input_error(path, "image has no pixels");
    check_pixel_budget(path, w, h);
    // Every chunk present (the offset table checked against the file) before any allocation.
    if (!in.isComplete()) input_error(path, "cannot read image: OpenEXR: the file ends early (incomplete)");
    const std::vector<std::string> names = color_channels(header.channels());
    if (names.empty()) return std::nullopt;
    for (const std::string& n : names)
      if (header.channels().findChannel(n)->type == Imf::UINT) return std::nullopt;
    FilePixels out;
    out.width = static_cast<int>(w), out.height = static_cast<int>(h);
    out.channels = static_cast<int>(names.size());
    out.float_data = true;
    out.values.resize(static_cast<size_t>(w) * h * out.channels);
    // Slices address pixel (x, y) of the data window as values[((y - y0) w + x - x0) nc + c].
    const size_t xs = sizeof(float) * out.channels, ys = xs * w;
    char* base = reinterpret_cast<char*>(out.values.data()) -
                 (static_cast<ptrdiff_t>(window.min.x) * xs + static_cast<ptrdiff_t>(window.min.y) * ys);
    Imf::FrameBuffer frame;
    for (int c = 0; c < out.channels; ++c)
      frame.insert(names[c], Imf::Slice(Imf::FLOAT, base + c * sizeof(float), xs, ys, 1, 1, 0.0));
    in.setFrameBuffer(frame);
    in.readPixels(window.min.y, window.max.y);
    return out;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    input_error(path, "cannot read image: OpenEXR: {}", e.what());
  }
}

std::optional<std::string> read_exr_attribute(const std::string& path, const std::string& name) {
  try {
    Imf::InputFile in(path.c_str());
    const auto* a = in.header().findTypedAttribute<Imf::StringAttribute>(name);
    return a ? a->value() : std::string();
  } catch (const std::exception&) {
    return std::string();
  }
}

void write_exr(const std::string& path, const std::string& tmp, const FileToWrite& file) {
  use_all_cores();
  try {
    Imf::Header header(file.width, file.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    const std::vector<std::string> names = file.channel_names();
    for (const std::string& n : names) header.channels().insert(n, Imf::Channel(Imf::FLOAT));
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
