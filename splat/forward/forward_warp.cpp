#include "splat/forward/forward_warp.hpp"

#include "core/geometry/footprint.hpp"

namespace splat {

ForwardWarpResult forward_warp(const Texture& texture, const Homography& h, const Filter& kernel, int width,
                               int height, const SplatOptions& options) {
  ForwardWarpResult r;
  const Homography inverse = h.inverse();
  const double max_footprint = splat_max_footprint(kernel);
  const TextureLevel& level = texture.level(0);
  SplatList splats;
  splats.reserve(static_cast<size_t>(level.width) * level.height);
  for (int j = 0; j < level.height; ++j)
    for (int i = 0; i < level.width; ++i) {
      ++r.samples;
      const Homography::Mapped m = inverse.map(Vec2(i + 0.5, j + 0.5));
      if (!(m.w > 0) || !m.u.allFinite()) {
        ++r.beyond_horizon;
        continue;
      }
      const Mat2 jac = clamp_footprint(h.jacobian(m.u), max_footprint);
      if (!jac.allFinite() || !(std::abs(jac.determinant()) > 1e-12)) {
        ++r.beyond_horizon;
        continue;
      }
      Splat s{};
      s.x = static_cast<float>(m.u.x()), s.y = static_cast<float>(m.u.y());
      s.j11 = static_cast<float>(jac(0, 0)), s.j12 = static_cast<float>(jac(0, 1));
      s.j21 = static_cast<float>(jac(1, 0)), s.j22 = static_cast<float>(jac(1, 1));
      s.color = level.at(i, j);
      s.face = 0;
      s.u = static_cast<float>(i + 0.5), s.v = static_cast<float>(j + 0.5), s.texel = 1;
      splats.push_back(s);
    }
  SplatOptions o = options;
  o.visibility = Visibility::none;  // a plane: nothing hides anything
  FaceMap map;                      // the warp's own: screen to texture is h, and there is no depth
  map.to_texture = h.matrix();
  map.to_screen = inverse.matrix();
  map.has_depth = false;
  r.splats = splat_all(kernel, splats, {map}, {}, width, height, Rgba{}, o);
  return r;
}

}  // namespace splat
