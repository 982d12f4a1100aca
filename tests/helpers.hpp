#pragma once
/// Shared test helpers: small textures, warps through the same code path as `splat warp`, and
/// the grating measurement of docs/design.md section 7.

#include <string>

#include <doctest/doctest.h>

#include "core/base/cpu_dispatch.hpp"
#include "core/filters/filter_registry.hpp"
#include "core/filters/homography_map.hpp"
#include "core/geometry/homography.hpp"
#include "core/texture/texture.hpp"
#include "mesh/data/triangle_mesh.hpp"
#include "splat/backward/backward.hpp"
#include "splat/forward/surface_samples.hpp"
#include "splat/scene/scene.hpp"

namespace splat::test {

/// A texture of deterministic pseudo-random values in [0, 1] (all four channels).
Image noise_image(int width, int height, uint32_t seed = 1);
/// One texel (i, j) of value 1 in all channels, the rest 0: the impulse.
Image impulse_image(int width, int height, int i, int j);

/// The affine homography u = m x + b.
Homography affine(const Mat2& m, const Vec2& b);

/// Backward warp of `image` by `h` with the filter `spec` into width x height.
Image warp(const Image& image, const Homography& h, const std::string& spec, int width, int height,
           Address address = Address::border, int threads = 2);

/// The fast build of a dispatched loop (core/base/cpu_dispatch.hpp), to be checked against its
/// portable build; where this CPU cannot run it, the portable build, with a "SKIPPED" message
/// that ctest reports the test by (tests/CMakeLists.txt), so that no test passes by comparing a
/// build with itself unseen.
template <class Fn>
Fn fast_build(const CpuDispatch<Fn>& builds) {
  if (cpu_supports(builds.fast_isa())) return builds.fast();
  MESSAGE("SKIPPED: this CPU has no " << to_string(builds.fast_isa())
                                      << ": only the portable build was checked");
  return builds.portable();
}

/// The forward tests' plane: a 256^2 zone plate on a 4 x 4 plane seen at a slant, 160 x 120,
/// unshaded, clamp addressing (a scene's JSON).
extern const char* const kSlantedPlane;

/// A scene's forward samples at the level of detail, as a render with `filter` makes them (its
/// max_footprint, lod_footprint half of it, its reconstruction), on 2 threads.
SurfaceSamples forward_samples(const Scene& scene, const std::string& filter);

/// Largest absolute difference over all channels.
double max_abs_diff(const Image& a, const Image& b);

/// Result of running the tool: exit code, stderr, stdout.
struct RunResult {
  int exit_code;
  std::string err, out;
};
RunResult run_tool(const std::string& args);

/// The bytes of a file ("" if it cannot be read).
std::string read_file(const std::string& path);

/// A fresh empty folder under the system's temporary folder, removed when the program exits.
std::string temp_folder(const std::string& name);

/// A mesh's area, its area-weighted centroid and mean UV: what two readers of one file agree on
/// whatever triangles they cut its polygons into.
struct Moments {
  double area = 0;
  Vec3 centroid = Vec3::Zero();
  Vec2 uv = Vec2::Zero();
};
Moments moments(const std::vector<const TriangleMesh*>& meshes);
/// CHECKs that Assimp's reading of `file` has the moments of `own` (a kept reader's) to 1e-9,
/// the mean UV too where `own` has UVs.
void check_assimp_agrees(const std::vector<const TriangleMesh*>& own, const std::string& file);

}  // namespace splat::test
