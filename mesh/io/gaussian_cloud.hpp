#pragma once
/// Gaussian splat scenes (3D Gaussian Splatting, Kerbl et al. 2023): anisotropic 3D Gaussians
/// with an opacity and a view-dependent colour, read from the two files trainers and viewers
/// exchange:
///   the 3DGS PLY: per vertex x y z; f_dc_0..2 (the colour's degree-0 spherical harmonic);
///     f_rest_0..(3 (K - 1) - 1), the higher bands stored channel-major (all of red's, then
///     green's, then blue's), K = (degree + 1)^2, so their count (0, 9, 24, 45) gives the degree
///     0 to 3; opacity as a logit; scale_0..2 as natural logs; rot_0..3 a quaternion, w first,
///     normalized on load; nx ny nz and other properties are ignored;
///   Mip-Splatting's PLY, the same with `filter_3D`;
///   SuperSplat's compressed PLY (PlayCanvas): chunks of 256 Gaussians quantized in their
///     chunk's bounds, four packed uints a Gaussian (docs/gaussians.md, "Files");
///   the 32-byte `.splat` layout (antimatter15's viewer): x y z and three linear scales as
///     float32, then R G B A as uint8 (the colour 0.5 + C0 f_dc and the opacity, times 255) and
///     the quaternion w x y z as uint8 (q 128 + 128); degree 0.
/// What a file holds is kept as the file means it (mesh/data/gaussian_cloud.hpp).

#include <string>
#include <vector>

#include "mesh/data/gaussian_cloud.hpp"

namespace splat {

struct GaussianReport {
  std::string format;  ///< "ply binary_little_endian", "ply ascii", ..., or "splat"
};

/// Reads a .ply or .splat file. An InputError names the file and the property, or the vertex and
/// the property, of anything it cannot read as Gaussians: a missing property, an f_rest count of
/// no degree, a value that is not finite, a scale whose exp is not a positive finite number, a
/// zero quaternion, a .splat file whose size is not a multiple of 32, no Gaussians at all.
GaussianCloud read_gaussians(const std::string& path, GaussianReport* report = nullptr);

/// True for the extensions read_gaussians takes when a scene names no kind (.splat; a .ply is a
/// Gaussian file when it has f_dc_0, or packed_position).
bool is_splat_file(const std::string& path);

/// A binary little-endian 3DGS PLY of the cloud (the properties as 3DGS writes them: x y z, nx ny
/// nz (zero), f_dc, f_rest channel-major, opacity as a logit, log scales, rotation). Written whole
/// or not at all.
void write_gaussians_ply(const std::string& path, const GaussianCloud& cloud);

}  // namespace splat
