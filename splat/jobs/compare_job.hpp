#pragma once
/// A comparison as a request (comparison.hpp): image A scored against the reference B, the whole
/// image, the interior and the boundary band. The band comes from a scene (its coverage and
/// depth edges), else from the alpha channel of B (or A) where one has it (coverage edges
/// only), else there is none. `splat compare` (which reads the files and chooses the values
/// compared) and Python's splat.compare are adapters over it.

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/image/image.hpp"
#include "core/measure/comparison.hpp"
#include "splat/jobs/caller.hpp"
#include "splat/jobs/scene_request.hpp"

namespace splat {

struct CompareSide {
  Image image;
  int channels = 4;  ///< as stored: 2 or 4 carry an alpha channel
  std::string name;  ///< the file, or "a" / "b"
};

struct CompareRequest {
  CompareSide a, b;
  std::optional<SceneRequest> scene;  ///< the band from its boundaries
  double band = 4;                    ///< band width d in pixels
  Luma luma = Luma::rec709;
  Caller caller = Caller::command_line;
};

struct CompareJob {
  Comparison comparison;
  std::string boundary_source;  ///< what the band was made from, in words
  nlohmann::json json;          ///< the comparison, luma, boundary_source and the distance bins
};

CompareJob run_compare(const CompareRequest& request);

/// The values a file is compared on (`splat compare --space`): `stored` what the files hold (PNG
/// against PNG on 8-bit codes / 255, EXR against EXR linear; a float file sRGB-encoded when the
/// other is not), `srgb` every float file encoded, `linear` every 8-bit file decoded.
enum class CompareSpace { stored, srgb, linear };
CompareSpace parse_compare_space(const std::string& name, const std::string& where);

/// The file at `path` as one side of a comparison, its values as `space` chooses them;
/// `other_float` says whether the other side's file holds floats.
CompareSide read_compare_side(const std::string& path, CompareSpace space, bool other_float);

/// The regions a comparison reports alone (`splat compare --mask`): all, interior, boundary.
void check_compare_mask(const std::string& mask, const std::string& where);

}  // namespace splat
