/// libFuzzer target: glTF files through tinygltf and splat's checks (accessors, nodes, materials).
/// Input starting "glTF" is read as .glb, anything else as .gltf. Bad input must end in
/// InputError, nothing else.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include "core/base/error.hpp"
#include "mesh/io/gltf.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const std::string path = "/tmp/splat-fuzz-" + std::to_string(::getpid()) + (glb ? ".glb" : ".gltf");
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    splat::load_gltf(path);
  } catch (const splat::InputError&) {
  }
  ::unlink(path.c_str());
  return 0;
}
