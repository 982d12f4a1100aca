#pragma once
/// Deferred shading (docs/design.md section 6; the paper after Zwicker et al.): one directional light and
/// an ambient term, applied per pixel after filtering, identically in both mappings.
///   none     the filtered texture color
///   lambert  albedo (ambient + (1 - ambient) max(0, n.l))
///   phong    lambert + specular max(0, n.h)^shininess (Blinn's half vector h), white
/// Two-sided: a normal facing away from the viewer is flipped, so open surfaces are lit from
/// either side.

#include <algorithm>
#include <cmath>

#include "core/geometry/linalg.hpp"
#include "core/image/image.hpp"
#include "splat/scene/scene.hpp"

namespace splat {

inline Rgba shade(const Rgba& albedo, Vec3 n, const Vec3& to_viewer, const ShadingDesc& s) {
  if (s.model == "none") return albedo;
  if (n.dot(to_viewer) < 0) n = -n;
  const Vec3 l = s.light_dir.normalized();
  const double diffuse = s.ambient + (1 - s.ambient) * std::max(0.0, n.dot(l));
  double specular = 0;
  if (s.model == "phong") {
    const Vec3 h = (l + to_viewer).normalized();
    specular = s.specular * std::pow(std::max(0.0, n.dot(h)), s.shininess);
  }
  const float d = static_cast<float>(diffuse), sp = static_cast<float>(specular);
  return {albedo.r * d + sp, albedo.g * d + sp, albedo.b * d + sp, albedo.a};
}

}  // namespace splat
