#pragma once
/// OpenImageIO, opened on demand. Linking Debian's libOpenImageIO loads some 260 shared
/// libraries (OpenCV, FFmpeg, GDAL, DCMTK, OpenVDB): 0.5 s and 134 MB before `main`. So only the
/// module splat_oiio.so links it, and it is loaded (dlopen) the first time one of its services
/// is needed: a format other than PNG, JPEG, TIFF and EXR, a layout the own readers leave to it,
/// or the `oiio` filter's TextureSystem. The module is found beside the program that uses splat
/// (BIN/../lib/splat/), in the build tree, in the install tree, or at $SPLAT_OIIO_MODULE.
///
/// The interface is this abstract class, compiled into both sides by the same compiler; the
/// module links none of splat's libraries, so its failures come back as messages, not exceptions.

#include <memory>
#include <string>

#include "core/image/io/file_pixels.hpp"

namespace splat::oiio {

/// One TextureSystem lookup's parameters (OIIO's TextureOpt, in splat's words).
struct LookupOptions {
  bool trilinear = false;  ///< else OIIO's anisotropic MIP mode
  int interpolation = 2;   ///< 0 bilinear, 1 bicubic, 2 smart bicubic
  int anisotropic = 32;
  int wrap = 0;    ///< along s: 0 black, 1 clamp, 2 periodic, 3 mirror
  int wrap_t = 0;  ///< along t, the same
};

/// A MIP-mapped texture file opened by a TextureSystem of its own.
class TextureFile {
 public:
  virtual ~TextureFile() = default;
  /// The calling thread's TextureSystem state (OIIO's Perthread).
  virtual void* thread_info() = 0;
  /// `n` lookups: query k is (s, t, ds/dx, dt/dx, ds/dy, dt/dy) at q[6k], RGBA to rgba[4k].
  virtual void texture(void* thread, const LookupOptions& options, int n, const float* q, float* rgba) = 0;
};

class Module {
 public:
  virtual ~Module() = default;
  /// Reads any format OIIO knows into `out` (first 4 channels; alpha as OIIO associates it).
  virtual bool read(const std::string& path, FilePixels& out, std::string& error) = 0;
  /// Writes `file` to `tmp` in the format `path`'s extension names.
  virtual bool write(const std::string& path, const std::string& tmp, const FileToWrite& file,
                     std::string& error) = 0;
  virtual bool can_write(const std::string& path) = 0;
  virtual std::string metadata(const std::string& path, const std::string& name) = 0;
  /// A tiled MIP-mapped EXR of the RGBA texels at `path` (box pyramid, as splat's), opened.
  virtual std::unique_ptr<TextureFile> make_texture(const float* rgba, int width, int height,
                                                    const std::string& path, std::string& error) = 0;
};

/// The module, loaded on first use; `why` says what needs it, for the error when it is missing.
Module& module(const std::string& why);

}  // namespace splat::oiio
