#include "splat/forward/texture_reconstruction.hpp"

#include <stdexcept>
#include <type_traits>

#include "core/filters/gather.hpp"
#include "core/filters/kernels.hpp"

namespace splat {

namespace {

// A footprint of 1/16 texel per pixel: every kernel of the list is then at its reconstruction
// (jsinc's sigma clamps to 1; ewa's (J J^T + I) / 4 is within 0.2% of I / 4), as backward's
// is at a magnification of 16.
constexpr double kMagnified = 1.0 / 16;

template <class K>
class KernelReconstruction final : public TextureReconstruction {
 public:
  explicit KernelReconstruction(const K& kernel)
      : m_kernel(kernel), m_footprint(kernel.footprint(Mat2::Identity() * kMagnified)) {}

  Rgba at(const Texture& texture, const Vec2& u) const override {
    if (texture.is_uniform()) return texture.level(0).at(0, 0);
    thread_local GatherScratch scratch;
    uint64_t texels = 0;
    return gather(m_kernel, m_footprint, texture.level(0), texture.address(), u.x(), u.y(), scratch, texels);
  }

 private:
  const K m_kernel;
  const typename K::Footprint m_footprint;
};

}  // namespace

std::unique_ptr<TextureReconstruction> make_reconstruction(const Filter& filter) {
  std::unique_ptr<TextureReconstruction> r;
  if (!visit_kernel_filter(filter, [&](const auto& kf) {
        using K = std::decay_t<decltype(kf.kernel())>;
        r = std::make_unique<KernelReconstruction<K>>(kf.kernel());
      }))
    throw std::logic_error("not a splattable filter: " + filter.to_string());
  return r;
}

}  // namespace splat
