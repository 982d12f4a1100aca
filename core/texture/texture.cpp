#include "core/texture/texture.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "core/base/error.hpp"

namespace splat {

Address parse_address(const std::string& name, const std::string& where) {
  if (name == "border") return Address::border;
  if (name == "clamp") return Address::clamp;
  if (name == "wrap") return Address::wrap;
  if (name == "mirror") return Address::mirror;
  usage_error(where, "unknown address mode '{}' (valid: border, clamp, wrap, mirror)", name);
}

std::string to_string(Address a) {
  switch (a) {
    case Address::border:
      return "border";
    case Address::clamp:
      return "clamp";
    case Address::wrap:
      return "wrap";
    case Address::mirror:
      return "mirror";
  }
  return "?";
}

Addressing parse_addressing(const std::string& text, const std::string& where) {
  const size_t comma = text.find(',');
  if (comma == std::string::npos) return Addressing(parse_address(text, where));
  return {parse_address(text.substr(0, comma), where), parse_address(text.substr(comma + 1), where)};
}

std::string to_string(const Addressing& a) {
  return a.s == a.t ? to_string(a.s) : fmt::format("[{}, {}]", to_string(a.s), to_string(a.t));
}

namespace {

// 2x2 box average. An odd size keeps its last row or column by averaging it with itself
// (clamping), so every texel of the finer level is counted and weights stay positive.
TextureLevel downsample(const TextureLevel& fine, int base_w, int base_h) {
  TextureLevel coarse;
  coarse.width = std::max(1, (fine.width + 1) / 2);
  coarse.height = std::max(1, (fine.height + 1) / 2);
  coarse.scale_s = static_cast<double>(base_w) / coarse.width;
  coarse.scale_t = static_cast<double>(base_h) / coarse.height;
  coarse.texels.resize(static_cast<size_t>(coarse.width) * coarse.height);
  tbb::parallel_for(0, coarse.height, [&](int j) {
    int j0 = std::min(2 * j, fine.height - 1), j1 = std::min(2 * j + 1, fine.height - 1);
    for (int i = 0; i < coarse.width; ++i) {
      int i0 = std::min(2 * i, fine.width - 1), i1 = std::min(2 * i + 1, fine.width - 1);
      Rgba sum = fine.at(i0, j0) + fine.at(i1, j0) + fine.at(i0, j1) + fine.at(i1, j1);
      coarse.texels[static_cast<size_t>(j) * coarse.width + i] = sum * 0.25f;
    }
  });
  return coarse;
}

}  // namespace

Texture::Texture(Image image, Addressing address) : m_address(address) {
  TextureLevel base;
  base.width = image.width();
  base.height = image.height();
  base.texels = image.release_pixels();
  auto constant = [](const TextureLevel& l) {
    return !l.texels.empty() && std::all_of(l.texels.begin(), l.texels.end(), [&](const Rgba& t) {
      const Rgba& a = l.texels[0];
      return t.r == a.r && t.g == a.g && t.b == a.b && t.a == a.a;
    });
  };
  m_uniform = constant(base);
  m_levels.push_back(std::move(base));
  while (m_levels.back().width > 1 || m_levels.back().height > 1)
    m_levels.push_back(downsample(m_levels.back(), width(), height()));
  m_first_constant = m_uniform ? 0 : 1;  // level 0 is looked at once
  while (m_first_constant + 1 < level_count() && !constant(m_levels[m_first_constant])) ++m_first_constant;
}

Image Texture::level0_image() const {
  Image img(width(), height());
  std::copy(m_levels[0].texels.begin(), m_levels[0].texels.end(), img.data());
  return img;
}

std::string Texture::to_string() const {
  return fmt::format("Texture({}x{}, {} levels, address={})", width(), height(), level_count(),
                     splat::to_string(m_address));
}

}  // namespace splat
