/// libFuzzer target: image files through splat's own readers (core/image/io/: libpng, libjpeg-turbo,
/// libtiff, OpenEXR), which take files from anywhere. The format comes from the file's first
/// bytes, as read_image finds it; OpenImageIO's module is pointed at nothing, so a file of another
/// format ends in the one-line error that names the missing module. Bad input must end in
/// InputError, nothing else.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "core/base/error.hpp"
#include "core/image/image_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool no_module = ::setenv("SPLAT_OIIO_MODULE", "/nonexistent/splat_oiio.so", 1) == 0;
  (void)no_module;
  const std::string path = "/tmp/splat-fuzz-image-" + std::to_string(::getpid());
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    (void)splat::read_image(path, splat::ColorSpace::automatic);
  } catch (const splat::InputError&) {
  }
  ::unlink(path.c_str());
  return 0;
}
