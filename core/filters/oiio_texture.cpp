#include "core/filters/oiio_texture.hpp"

#include <atomic>
#include <filesystem>

#include <fmt/format.h>
#include <unistd.h>

#include "core/base/error.hpp"
#include "core/image/io/oiio_module.hpp"

namespace splat {

namespace fs = std::filesystem;

struct OiioTextureFilter::State {
  std::unique_ptr<oiio::TextureFile> file;
  std::string path;
  oiio::LookupOptions options;
  int width = 0, height = 0;
};

OiioTextureFilter::OiioTextureFilter(std::string mip, std::string interp, int anisotropic)
    : m_mip(std::move(mip)), m_interp(std::move(interp)), m_anisotropic(anisotropic) {}

OiioTextureFilter::~OiioTextureFilter() {
  if (m_state) {
    m_state->file.reset();
    std::error_code ec;
    fs::remove(m_state->path, ec);
  }
}

std::string OiioTextureFilter::to_string() const {
  return fmt::format("oiio:mip={},interp={},anisotropic={}", m_mip, m_interp, m_anisotropic);
}

void OiioTextureFilter::prepare(const Texture& texture) {
  static std::atomic<int> counter{0};
  oiio::Module& module = oiio::module("filter oiio");
  auto state = std::make_unique<State>();
  state->width = texture.width();
  state->height = texture.height();
  state->options.trilinear = m_mip == "trilinear";
  state->options.interpolation = m_interp == "bilinear" ? 0 : m_interp == "bicubic" ? 1 : 2;
  state->options.anisotropic = m_anisotropic;
  auto wrap = [](Address a) {
    return a == Address::mirror ? 3 : a == Address::wrap ? 2 : a == Address::clamp ? 1 : 0;
  };
  state->options.wrap = wrap(texture.address().s), state->options.wrap_t = wrap(texture.address().t);
  state->path =
      (fs::temp_directory_path() / fmt::format("splat-oiio-{}-{}.exr", ::getpid(), counter++)).string();
  const Image img = texture.level0_image();
  std::string error;
  state->file = module.make_texture(&img.data()[0].r, img.width(), img.height(), state->path, error);
  if (!state->file) input_error(state->path, "{}", error);
  m_state = std::move(state);
}

void OiioTextureFilter::render(const Texture&, const ScreenMap& map, const Tile& tile, TileOutput out,
                               FilterStats& stats) const {
  if (!m_state) throw std::logic_error("oiio filter used before prepare()");
  void* thread = m_state->file->thread_info();
  const double w = m_state->width, h = m_state->height;
  const int n = tile.width();
  std::vector<TexelQuery> queries(n);
  std::vector<float> q(6 * static_cast<size_t>(n)), rgba(4 * static_cast<size_t>(n));
  std::vector<int> valid(n);
  for (int y = tile.y0; y < tile.y1; ++y) {
    map.map_span(y, tile.x0, tile.x1, queries.data());
    // The row's valid queries in texture units (u / size, the columns of J / size), one call.
    int m = 0;
    for (int i = 0; i < n; ++i) {
      const TexelQuery& t = queries[i];
      ++stats.lookups;
      if (!t.valid) {
        ++stats.invalid;
        continue;
      }
      const Mat2& j = t.jacobian;
      float* p = &q[6 * static_cast<size_t>(m)];
      p[0] = static_cast<float>(t.u.x() / w), p[1] = static_cast<float>(t.u.y() / h);
      p[2] = static_cast<float>(j(0, 0) / w), p[3] = static_cast<float>(j(1, 0) / h);
      p[4] = static_cast<float>(j(0, 1) / w), p[5] = static_cast<float>(j(1, 1) / h);
      valid[m++] = i;
    }
    m_state->file->texture(thread, m_state->options, m, q.data(), rgba.data());
    for (int i = 0; i < n; ++i) out.at(tile.x0 + i, y) = Rgba{};
    for (int k = 0; k < m; ++k) {
      const float* c = &rgba[4 * static_cast<size_t>(k)];
      out.at(tile.x0 + valid[k], y) = Rgba{c[0], c[1], c[2], c[3]};
    }
  }
}

FilterEntry oiio_entry() {
  return {"oiio",
          "OpenImageIO's TextureSystem fed the same derivatives (backward only)",
          {{"mip", "aniso", "MIP mode: aniso or trilinear"},
           {"interp", "smartbicubic", "interpolation: bilinear, bicubic, smartbicubic"},
           {"anisotropic", 32, "maximum anisotropy (probes along the major axis)"}},
          [](const Params& p) -> std::unique_ptr<Filter> {
            return std::make_unique<OiioTextureFilter>(
                p.choice("mip", {"aniso", "trilinear"}),
                p.choice("interp", {"bilinear", "bicubic", "smartbicubic"}),
                p.integer_in("anisotropic", 1, 1024));
          }};
}

}  // namespace splat
