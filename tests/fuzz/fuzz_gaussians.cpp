/// libFuzzer target: Gaussian splat files through their reader. The first byte picks the format
/// ('s' .splat, others a 3DGS .ply); the rest is the file. Bad input must end in InputError,
/// nothing else, and a cloud read must be whole: finite, positive scales, unit quaternions,
/// opacities in [0, 1].
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "core/base/error.hpp"
#include "mesh/io/gaussian_cloud.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const std::string path =
      "/tmp/splat-fuzz-gaussians-" + std::to_string(::getpid()) + (data[0] == 's' ? ".splat" : ".ply");
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    const splat::GaussianCloud c = splat::read_gaussians(path);
    const size_t n = c.size();
    if (c.scale.size() != n || c.rotation.size() != n || c.opacity.size() != n ||
        c.sh.size() != n * c.coefficients() * 3)
      std::abort();
    for (size_t i = 0; i < n; ++i) {
      if (!c.position[i].allFinite() || !(c.scale[i].minCoeff() > 0) || !c.scale[i].allFinite()) std::abort();
      if (std::abs(c.rotation[i].norm() - 1) > 1e-4 || !(c.opacity[i] >= 0 && c.opacity[i] <= 1))
        std::abort();
    }
  } catch (const splat::InputError&) {
  }
  ::unlink(path.c_str());
  return 0;
}
