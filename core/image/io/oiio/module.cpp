// splat_oiio.so: OpenImageIO's readers, writers and TextureSystem behind oiio::Module. Loaded by
// core/image/io/oiio_module.cpp; links OpenImageIO and none of splat's libraries.
#include <algorithm>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>

#include "core/image/io/file_options.hpp"
#include "core/image/io/oiio_module.hpp"

namespace splat::oiio {

namespace OIIO = OIIO_NAMESPACE;

namespace {

// OIIO's message, or a plain one where it gives none (a truncated file, say).
std::string reason(const std::string& oiio_error) {
  return oiio_error.empty() ? "truncated or not an image of a known format" : oiio_error;
}

struct TextureSystemDeleter {
  void operator()(OIIO::TextureSystem* ts) const { OIIO::TextureSystem::destroy(ts); }
};

class OiioTextureFile : public TextureFile {
 public:
  std::unique_ptr<OIIO::TextureSystem, TextureSystemDeleter> system;
  OIIO::TextureSystem::TextureHandle* handle = nullptr;

  void* thread_info() override { return system->get_perthread_info(); }

  void texture(void* thread, const LookupOptions& o, int n, const float* q, float* rgba) override {
    OIIO::TextureOpt opt;
    opt.mipmode = o.trilinear ? OIIO::TextureOpt::MipModeTrilinear : OIIO::TextureOpt::MipModeAniso;
    opt.interpmode = o.interpolation == 0   ? OIIO::TextureOpt::InterpBilinear
                     : o.interpolation == 1 ? OIIO::TextureOpt::InterpBicubic
                                            : OIIO::TextureOpt::InterpSmartBicubic;
    opt.anisotropic = o.anisotropic;
    auto wrap = [](int w) {
      return w == 3   ? OIIO::TextureOpt::WrapMirror
             : w == 2 ? OIIO::TextureOpt::WrapPeriodic
             : w == 1 ? OIIO::TextureOpt::WrapClamp
                      : OIIO::TextureOpt::WrapBlack;
    };
    opt.swrap = wrap(o.wrap), opt.twrap = wrap(o.wrap_t);
    auto* info = static_cast<OIIO::TextureSystem::Perthread*>(thread);
    for (int k = 0; k < n; ++k, q += 6, rgba += 4) {
      rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0;
      system->texture(handle, info, opt, q[0], q[1], q[2], q[3], q[4], q[5], 4, rgba);
    }
  }
};

class OiioModule : public Module {
 public:
  bool read(const std::string& path, FilePixels& out, std::string& error) override {
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
      error = "cannot read image: " + reason(OIIO::geterror());
      return false;
    }
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) {
      error = "image has no pixels";
      return false;
    }
    if (static_cast<double>(spec.width) * spec.height > 1 << 28) {
      error = "image of " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
              " is larger than the 268M-pixel budget";
      return false;
    }
    const auto base = spec.format.basetype;
    out.width = spec.width, out.height = spec.height;
    out.channels = std::min(spec.nchannels, 4);  // extra channels are ignored
    out.float_data =
        base == OIIO::TypeDesc::FLOAT || base == OIIO::TypeDesc::HALF || base == OIIO::TypeDesc::DOUBLE;
    out.associated = true;  // OIIO associates alpha on reading
    out.colorspace = spec.get_string_attribute("oiio:ColorSpace");
    const size_t values = static_cast<size_t>(spec.width) * spec.height * out.channels;
    bool ok;
    if (base == OIIO::TypeDesc::UINT8) {
      out.codes.resize(values);
      ok = in->read_image(0, 0, 0, out.channels, OIIO::TypeDesc::UINT8, out.codes.data());
    } else {
      out.values.resize(values);
      ok = in->read_image(0, 0, 0, out.channels, OIIO::TypeDesc::FLOAT, out.values.data());
    }
    if (!ok) error = "cannot read image: " + reason(in->geterror());
    return ok;
  }

  bool write(const std::string& path, const std::string& tmp, const FileToWrite& file,
             std::string& error) override {
    const OIIO::TypeDesc format = file.float_format ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::UINT8;
    OIIO::ImageSpec spec(file.width, file.height, file.channels(), format);
    spec.channelnames = file.channel_names();
    spec.alpha_channel = file.color_channels == 2 ? 1 : file.color_channels == 4 ? 3 : -1;
    // Alpha as write_image stores it: straight in integer files, premultiplied in float ones.
    if (!file.float_format) spec.attribute("oiio:UnassociatedAlpha", 1);
    if (file.float_format) spec.attribute("compression", "zip");
    spec.attribute("png:compressionLevel", 1);  // as core/image/io/png_file.cpp: zlib level 1, Up filter
    spec.attribute("png:filter", 0x20);
    for (const auto& [k, v] : file.attributes()) spec.attribute(k, v);
    for (const auto& [k, m] : file.options->matrices) {
      if (file.float_format)
        spec.attribute(k, OIIO::TypeMatrix44, m.data());
      else
        spec.attribute(k, FileToWrite::matrix_text(m.data()));
    }
    if (file.float_format && spec.find_attribute("DateTime") == nullptr)
      spec.attribute("DateTime", "1970:01:01 00:00:00");
    auto out = OIIO::ImageOutput::create(path);
    if (!out) {
      error = "cannot write this format: " + OIIO::geterror();
      return false;
    }
    const bool ok = out->open(tmp, spec) && out->write_image(format, file.data) && out->close();
    if (!ok) error = "cannot write image: " + out->geterror();
    return ok;
  }

  bool can_write(const std::string& path) override { return OIIO::ImageOutput::create(path) != nullptr; }

  std::string metadata(const std::string& path, const std::string& name) override {
    auto in = OIIO::ImageInput::open(path);
    if (!in) return "";
    const std::string value = in->spec().get_string_attribute(name);
    in->close();
    return value;
  }

  std::unique_ptr<TextureFile> make_texture(const float* rgba, int width, int height, const std::string& path,
                                            std::string& error) override {
    OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::FLOAT);
    spec.attribute("oiio:ColorSpace", "Linear");
    OIIO::ImageBuf buf(spec, const_cast<float*>(rgba));
    OIIO::ImageSpec config;
    config.attribute("maketx:filtername", "box");  // the same box pyramid as splat's
    config.attribute("maketx:fixnan", "none");
    config.tile_width = config.tile_height = 64;
    config.attribute("compression", "none");
    if (!OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture, buf, path, config)) {
      error = "OpenImageIO make_texture failed: " + OIIO::geterror();
      return nullptr;
    }
    auto file = std::make_unique<OiioTextureFile>();
    file->system.reset(OIIO::TextureSystem::create(/*shared=*/false));
    file->system->attribute("max_memory_MB", 2048.0f);
    file->system->attribute("autotile", 0);
    file->handle = file->system->get_texture_handle(OIIO::ustring(path));
    if (!file->handle) {
      error = "OpenImageIO cannot open its texture: " + file->system->geterror();
      return nullptr;
    }
    return file;
  }
};

}  // namespace

}  // namespace splat::oiio

// A splat::oiio::Module* (core/base/plugin.hpp's entries all return void*).
extern "C" __attribute__((visibility("default"))) void* splat_oiio_module() {
  static splat::oiio::OiioModule module;
  return static_cast<splat::oiio::Module*>(&module);
}
