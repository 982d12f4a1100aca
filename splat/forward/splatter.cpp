#include "splat/forward/splatter.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/base/error.hpp"
#include "core/filters/kernels.hpp"
#include "splat/forward/splatter_impl.hpp"

namespace splat {

bool is_splattable(const Filter& f) {
  return visit_kernel_filter(f, [](const auto&) {});
}

void require_splattable(const Filter& filter, const std::string& spec, const std::string& where) {
  if (!is_splattable(filter))
    usage_error(where, "'{}' is backward only; forward mapping splats {}", spec, kernel_names_in_words());
}

double splat_max_footprint(const Filter& f) {
  double m = 0;
  if (!visit_kernel_filter(f, [&](const auto& kf) { m = kf.max_footprint(); }))
    throw std::logic_error("not a splattable filter: " + f.to_string());
  return m > 0 && m < 1e29 ? m : 1e29;  // tent and box have no budget (1e30)
}

double splat_face_reach(const Filter& f) {
  double reach = 0;
  if (!visit_kernel_filter(f, [&](const auto& kf) { reach = splatting::reach_past_face(kf.kernel()); }))
    throw std::logic_error("not a splattable filter: " + f.to_string());
  return reach;
}

bool face_reaches_window(const FaceMap& m, double face_reach, const PixelWindow& w) {
  if (w.empty() || !m.has_image) return true;
  const splatting::Box b = splatting::near_face_box(m, face_reach);
  return b.x0 < w.x1 && b.x1 > w.x0 && b.y0 < w.y1 && b.y1 > w.y0;
}

PixelWindow splat_frame(const PixelWindow& w, int width, int height) {
  if (w.empty()) return {0, 0, width, height};
  constexpr int k = splatting::kTile;
  return {w.x0 / k * k, w.y0 / k * k, std::min(width, (w.x1 + k - 1) / k * k),
          std::min(height, (w.y1 + k - 1) / k * k)};
}

Splatter::~Splatter() = default;

void Splatter::add(std::span<const std::span<const Splat>> parts) {
  m_impl->add(parts);
}

void Splatter::add(const SplatList& splats) {
  const std::span<const Splat> part(splats.data(), splats.size());
  m_impl->add({&part, 1});
}

SplatResult Splatter::finish(const Rgba& background) {
  return m_impl->finish(background);
}

SplatResult splat_all(const Filter& filter, const SplatList& splats, const std::vector<FaceMap>& maps,
                      const std::vector<float>& visible_depth, int width, int height, const Rgba& background,
                      const SplatOptions& o) {
  Splatter s(filter, maps, visible_depth, width, height, o);
  s.add(splats);
  return s.finish(background);
}

}  // namespace splat
