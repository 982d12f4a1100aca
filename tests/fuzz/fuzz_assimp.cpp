/// libFuzzer target: the formats read through Assimp (mesh/io/assimp_file.hpp), from the child
/// process's import through the scene sent back to the parts splat builds of it. The input's
/// first byte picks the extension (and with it Assimp's importer), the rest is the file. Bad
/// input must end in InputError, nothing else: a crash or a loop inside Assimp is the child's,
/// and comes back as a refusal.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "core/base/error.hpp"
#include "mesh/io/model_parts.hpp"

namespace {
const char* const kExtensions[] = {".dae",  ".fbx", ".3ds", ".x",   ".blend", ".ac",  ".ase", ".lwo",
                                   ".ms3d", ".md2", ".3mf", ".amf", ".b3d",   ".q3o", ".nff", ".smd"};
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // Shorter than libFuzzer's -timeout: an import that loops is refused before it is a finding.
  setenv("SPLAT_ASSIMP_SECONDS", "5", 1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const char* ext = kExtensions[data[0] % (sizeof kExtensions / sizeof kExtensions[0])];
  const std::string path = "/tmp/splat-fuzz-" + std::to_string(::getpid()) + ext;
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    splat::load_model_parts(path);
    splat::model_camera_count(path);
  } catch (const splat::InputError&) {
  }
  ::unlink(path.c_str());
  return 0;
}
