/// libFuzzer target: mesh files through OpenMesh and validation. The first byte picks the format
/// ('o' OBJ, 'p' PLY, 'f' OFF, 's' STL, others by their value mod 4); the rest is the file. Bad
/// input must end in InputError, nothing else.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "core/base/error.hpp"
#include "mesh/io/load.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* extensions[] = {".obj", ".ply", ".off", ".stl"};
  const int format = data[0] == 'o'   ? 0
                     : data[0] == 'p' ? 1
                     : data[0] == 'f' ? 2
                     : data[0] == 's' ? 3
                                      : data[0] % 4;
  const std::string path = "/tmp/splat-fuzz-" + std::to_string(::getpid()) + extensions[format];
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    splat::MeshReport report;
    splat::load_mesh(path, &report);
  } catch (const splat::InputError&) {
  }
  ::unlink(path.c_str());
  return 0;
}
