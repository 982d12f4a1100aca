#pragma once
/// The render policies a scene's `render` object names (docs/scene-format.md): parsed into these
/// enums once, by the scene reader and the options that override it, and used as enums from
/// there on; their names, in each enum's order, are what files, options and stats say.

#include <array>
#include <string>
#include <string_view>

namespace splat {

/// Which splats a pixel keeps (docs/forward.md, "Visibility").
enum class Visibility { mesh_depth, coverage, fuzzy, none };
/// How a pixel's sums become its color: sum w c / sum w, sum w c, or the normalized color over
/// the background by coverage clamp(sum w, 0, 1).
enum class Normalization { normalize, none, alpha };
/// Which screen pixels a splat reaches (splatter.hpp).
enum class SplatSupport { footprint, kernel };
/// The forward's samples: the level of detail (`pyramid`), one a level-0 texel (`level0`), or the
/// pyramid unless the fuzzy z-buffer is on (`automatic`, named "auto").
enum class ForwardLevels { automatic, level0, pyramid };
/// A Gaussian's image (docs/gaussians.md, "Two image models"): 3DGS's affine splat, the 2D
/// Gaussian of the projection's Jacobian at its mean (`affine`), or its integral along each
/// pixel's ray (`ray`).
enum class GaussianModel { affine, ray };

namespace policies {
template <class E>
struct Names;
template <>
struct Names<Visibility> {
  static constexpr const char* what = "visibility";
  static constexpr std::array<const char*, 4> names = {"mesh-depth", "coverage", "fuzzy", "none"};
};
template <>
struct Names<Normalization> {
  static constexpr const char* what = "normalization";
  static constexpr std::array<const char*, 3> names = {"normalize", "none", "alpha"};
};
template <>
struct Names<SplatSupport> {
  static constexpr const char* what = "splat support";
  static constexpr std::array<const char*, 2> names = {"footprint", "kernel"};
};
template <>
struct Names<ForwardLevels> {
  static constexpr const char* what = "forward levels";
  static constexpr std::array<const char*, 3> names = {"auto", "level0", "pyramid"};
};

template <>
struct Names<GaussianModel> {
  static constexpr const char* what = "Gaussian model";
  static constexpr std::array<const char*, 2> names = {"affine", "ray"};
};

/// A UsageError naming `where`: "unknown WHAT 'TEXT' (valid: a, b, c)".
[[noreturn]] void unknown(const char* what, std::string_view text, const std::string& valid,
                          const std::string& where);
}  // namespace policies

/// The policy's name ("mesh-depth", "alpha", ...).
template <class E>
std::string to_string(E policy) {
  return policies::Names<E>::names[static_cast<size_t>(policy)];
}

/// The policy named `text`, or a UsageError naming `where` and the valid names.
template <class E>
E parse_policy(std::string_view text, const std::string& where) {
  const auto& names = policies::Names<E>::names;
  std::string valid;
  for (size_t i = 0; i < names.size(); ++i) {
    if (text == names[i]) return static_cast<E>(i);
    valid += (i ? ", " : "") + std::string(names[i]);
  }
  policies::unknown(policies::Names<E>::what, text, valid, where);
}

}  // namespace splat
