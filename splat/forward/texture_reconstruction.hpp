#pragma once
/// The texture's value at a point between its texels, for the samples of the forward's magnified
/// levels (docs/forward.md, "Every scale"): where a texel's image spans many pixels, a face is
/// sampled finer than its texels, and each sample takes the texture reconstructed at its own
/// point. The reconstruction is the filter's own kernel at a magnified footprint, the gather
/// backward mapping does at the same point when it magnifies (core/filters/gather.hpp): for the
/// sinc family (jsinc, jsinc-aniso, jinc's Lanczos-3 hand-over) the windowed sinc of one texel,
/// an interpolating kernel (1 at its own texel's center, 0 at the others); for ewa and gaussian
/// their Gaussian of half a texel, which does not interpolate but is what backward shows. So the
/// two mappings reconstruct a magnified texture alike, and where the forward's samples are
/// denser than the texels the splat's kernel of about a pixel only resamples that signal.

#include <memory>

#include "core/filters/filter.hpp"
#include "core/texture/texture.hpp"

namespace splat {

class TextureReconstruction {
 public:
  virtual ~TextureReconstruction() = default;
  /// The level-0 texture at u (level-0 texels), with its addressing; a uniform texture's value
  /// without a gather.
  virtual Rgba at(const Texture& texture, const Vec2& u) const = 0;
};

/// The reconstruction of a splattable filter (is_splattable).
std::unique_ptr<TextureReconstruction> make_reconstruction(const Filter& filter);

}  // namespace splat
