#pragma once
/// `oiio`: OpenImageIO's TextureSystem fed the same derivatives, the peer to beat. `prepare`
/// writes the level-0 texels (linear float) to a temporary tiled, MIP-mapped OpenEXR file with
/// OIIO's own make_texture; each lookup passes u / size and the columns of J / size as
/// (dsdx, dtdx) and (dsdy, dtdy). The file is removed when the filter is destroyed.

#include <memory>
#include <string>

#include "core/filters/filter.hpp"
#include "core/filters/filter_entry.hpp"

namespace splat {

class OiioTextureFilter : public Filter {
 public:
  /// mip: "aniso" or "trilinear"; interp: "bilinear", "bicubic" or "smartbicubic".
  OiioTextureFilter(std::string mip, std::string interp, int anisotropic);
  ~OiioTextureFilter() override;

  std::string to_string() const override;
  void prepare(const Texture& texture) override;
  void render(const Texture& texture, const ScreenMap& map, const Tile& tile, TileOutput out,
              FilterStats& stats) const override;

 private:
  struct State;
  std::string m_mip, m_interp;
  int m_anisotropic;
  std::unique_ptr<State> m_state;
};

/// The registry's `oiio`.
FilterEntry oiio_entry();

}  // namespace splat
