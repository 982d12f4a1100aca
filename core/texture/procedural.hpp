#pragma once
/// Procedural textures, made in memory so that no binary file needs to ship (docs/design.md section 8).
/// Values are linear RGBA; texel (i, j) is evaluated at its center (i + 1/2, j + 1/2).
///   checker    `checks` squares along each axis, colors `a` and `b`
///   zoneplate  0.5 + 0.5 cos(pi r^2 / width): local frequency r / width cycles per texel,
///              1/2 (Nyquist) at the edge's midpoint
///   grating    mean + amplitude cos(2 pi f d.u + phase), d = (cos angle, sin angle), f in
///              cycles per texel: the input of the frequency measurements
///   text       lines of `text` in DejaVuSans (OIIO render_text), dark on light
///   constant   one color

#include <memory>
#include <string>

#include "core/base/registry.hpp"
#include "core/image/image.hpp"

namespace splat {

class Procedural {
 public:
  virtual ~Procedural() = default;
  virtual Image generate() const = 0;
  virtual std::string to_string() const = 0;
};

const Registry<Procedural>& procedural_registry();

/// "checker:checks=8,size=[512,512]" and so on.
Image make_procedural(const std::string& spec, const std::string& where);

}  // namespace splat
