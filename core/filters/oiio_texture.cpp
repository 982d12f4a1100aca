#include "core/filters/oiio_texture.hpp"

#include <atomic>
#include <filesystem>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/texture.h>
#include <fmt/format.h>
#include <unistd.h>

#include "core/error.hpp"

namespace splat {

namespace OIIO = OIIO_NAMESPACE;
namespace fs = std::filesystem;

struct TextureSystemDeleter {
  void operator()(OIIO::TextureSystem* ts) const { OIIO::TextureSystem::destroy(ts); }
};

struct OiioTextureFilter::State {
  std::unique_ptr<OIIO::TextureSystem, TextureSystemDeleter> system;
  std::string path;
  OIIO::ustring name;
  OIIO::TextureSystem::TextureHandle* handle = nullptr;
  int width = 0, height = 0;
  Address address = Address::border;
};

OiioTextureFilter::OiioTextureFilter(std::string mip, std::string interp, int anisotropic)
    : m_mip(std::move(mip)), m_interp(std::move(interp)), m_anisotropic(anisotropic) {}

OiioTextureFilter::~OiioTextureFilter() {
  if (m_state) {
    m_state->system.reset();
    std::error_code ec;
    fs::remove(m_state->path, ec);
  }
}

std::string OiioTextureFilter::to_string() const {
  return fmt::format("oiio:mip={},interp={},anisotropic={}", m_mip, m_interp, m_anisotropic);
}

void OiioTextureFilter::prepare(const Texture& texture) {
  static std::atomic<int> counter{0};
  auto state = std::make_unique<State>();
  state->width = texture.width();
  state->height = texture.height();
  state->address = texture.address();
  state->path =
      (fs::temp_directory_path() / fmt::format("splat-oiio-{}-{}.exr", ::getpid(), counter++)).string();

  const Image img = texture.level0_image();
  OIIO::ImageSpec spec(img.width(), img.height(), 4, OIIO::TypeDesc::FLOAT);
  spec.attribute("oiio:ColorSpace", "Linear");
  OIIO::ImageBuf buf(spec, const_cast<Rgba*>(img.data()));
  OIIO::ImageSpec config;
  config.attribute("maketx:filtername", "box");  // the same box pyramid as ours
  config.attribute("maketx:fixnan", "none");
  config.tile_width = config.tile_height = 64;
  config.attribute("compression", "none");
  if (!OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture, buf, state->path, config))
    input_error(state->path, "OpenImageIO make_texture failed: {}", OIIO::geterror());

  state->system.reset(OIIO::TextureSystem::create(/*shared=*/false));
  state->system->attribute("max_memory_MB", 2048.0f);
  state->system->attribute("autotile", 0);
  state->name = OIIO::ustring(state->path);
  state->handle = state->system->get_texture_handle(state->name);
  if (!state->handle)
    input_error(state->path, "OpenImageIO cannot open its texture: {}", state->system->geterror());
  m_state = std::move(state);
}

void OiioTextureFilter::render(const Texture&, const ScreenMap& map, const Tile& tile, TileOutput out,
                               FilterStats& stats) const {
  if (!m_state) throw std::logic_error("oiio filter used before prepare()");
  OIIO::TextureSystem& ts = *m_state->system;
  OIIO::TextureSystem::Perthread* thread_info = ts.get_perthread_info();
  OIIO::TextureOpt opt;
  opt.mipmode = m_mip == "trilinear" ? OIIO::TextureOpt::MipModeTrilinear : OIIO::TextureOpt::MipModeAniso;
  opt.interpmode = m_interp == "bilinear"  ? OIIO::TextureOpt::InterpBilinear
                   : m_interp == "bicubic" ? OIIO::TextureOpt::InterpBicubic
                                           : OIIO::TextureOpt::InterpSmartBicubic;
  opt.anisotropic = m_anisotropic;
  const auto wrap = m_state->address == Address::wrap    ? OIIO::TextureOpt::WrapPeriodic
                    : m_state->address == Address::clamp ? OIIO::TextureOpt::WrapClamp
                                                         : OIIO::TextureOpt::WrapBlack;
  opt.swrap = opt.twrap = wrap;
  const double w = m_state->width, h = m_state->height;
  std::vector<TexelQuery> queries(tile.width());
  for (int y = tile.y0; y < tile.y1; ++y) {
    map.map_span(y, tile.x0, tile.x1, queries.data());
    for (int x = tile.x0; x < tile.x1; ++x) {
      const TexelQuery& q = queries[x - tile.x0];
      ++stats.lookups;
      Rgba c{};
      if (!q.valid) {
        ++stats.invalid;
      } else {
        const Mat2& j = q.jacobian;
        float result[4] = {0, 0, 0, 0};
        ts.texture(m_state->handle, thread_info, opt, static_cast<float>(q.u.x() / w),
                   static_cast<float>(q.u.y() / h), static_cast<float>(j(0, 0) / w),
                   static_cast<float>(j(1, 0) / h), static_cast<float>(j(0, 1) / w),
                   static_cast<float>(j(1, 1) / h), 4, result);
        c = {result[0], result[1], result[2], result[3]};
      }
      out.at(x, y) = c;
    }
  }
}

}  // namespace splat
