/// libFuzzer target: point clouds through their reader and the neighbour estimates. The first
/// byte picks the format ('p' PLY, 'x' XYZ, 'o' OBJ, others by their value mod 3); the rest is
/// the file. Bad
/// input must end in InputError, nothing else, and a cloud read must be whole and finite.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "core/base/error.hpp"
#include "mesh/io/point_cloud.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const char* const extensions[3] = {".ply", ".xyz", ".obj"};
  const int format = data[0] == 'p' ? 0 : data[0] == 'x' ? 1 : data[0] == 'o' ? 2 : data[0] % 3;
  const std::string path = "/tmp/splat-fuzz-points-" + std::to_string(::getpid()) + extensions[format];
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    const splat::PointCloud c = splat::read_point_cloud(path);
    if (c.normal.size() != c.size() || c.color.size() != c.size() || c.radius.size() != c.size())
      std::abort();
    for (size_t i = 0; i < c.size(); ++i)
      if (!c.position[i].allFinite() || !c.normal[i].allFinite() || !(c.radius[i] > 0)) std::abort();
  } catch (const splat::InputError&) {
  }
  ::unlink(path.c_str());
  return 0;
}
