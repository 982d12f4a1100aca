#pragma once
/// The backward-lookup interface shared by `splat warp` and (later) the mesh renderers.
///
/// A `ScreenMap` says, for each output pixel, where its center lands in texture space (`u`, in
/// level-0 texel units) and the Jacobian J = du/dx there (texels per pixel, paper Eq. 2). A
/// `Filter` turns that into colors for one tile of output. The virtual call is per tile; the
/// per-pixel loops inside are templates over the concrete kernel (STYLE.md 5).

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "core/base/parallel.hpp"
#include "core/geometry/linalg.hpp"
#include "core/image/image.hpp"
#include "core/texture/texture.hpp"

namespace splat {

struct TexelQuery {
  Vec2 u;
  Mat2 jacobian;
  bool valid = false;  ///< false: the pixel maps nowhere (beyond the horizon, non-finite)
};

class ScreenMap {
 public:
  virtual ~ScreenMap() = default;
  /// Queries for the pixel centers (x + 1/2, y + 1/2), x in [x0, x1), into `out[0 .. x1-x0)`.
  virtual void map_span(int y, int x0, int x1, TexelQuery* out) const = 0;
  /// The exact map at any screen point (for supersampling); false where it maps nowhere.
  virtual bool map_point(const Vec2& x, Vec2* u) const = 0;
};

/// Counters every filter keeps; summed over tiles (order-independent integers).
struct FilterStats {
  uint64_t lookups = 0;         ///< pixels filtered
  uint64_t invalid = 0;         ///< pixels that mapped nowhere (given the border value)
  uint64_t texels = 0;          ///< texels read (kernel evaluations)
  uint64_t footprint_caps = 0;  ///< lookups moved to a coarser pyramid level by max_footprint
  uint64_t undersampled = 0;    ///< supersampling: pixels with more texels per axis than samples
  uint64_t background = 0;      ///< scene renders: pixels of another object or of none (not filtered)

  void merge(const FilterStats& o) {
    lookups += o.lookups, invalid += o.invalid, texels += o.texels;
    footprint_caps += o.footprint_caps, undersampled += o.undersampled, background += o.background;
  }
  nlohmann::json to_json() const {
    return {{"lookups", lookups},           {"invalid", invalid},
            {"texels_read", texels},        {"footprint_caps", footprint_caps},
            {"undersampled", undersampled}, {"background", background}};
  }
};

/// Where `Filter::render` puts a tile's pixels: output pixel (x, y), in the output's own
/// coordinates, is at(x, y). Over the whole output image, or over an image of the tile alone
/// (its first pixel the tile's corner), so a job can take its output tile by tile without
/// holding all of it, while every filter still works in output coordinates (the supersampler's
/// jitter, say, is a function of them).
class TileOutput {
 public:
  TileOutput(Image& image) : m_image(image) {}  // NOLINT: the whole output, implicitly
  TileOutput(Image& image, int x0, int y0) : m_image(image), m_x0(x0), m_y0(y0) {}
  Rgba& at(int x, int y) const { return m_image.at(x - m_x0, y - m_y0); }

 private:
  Image& m_image;
  int m_x0 = 0, m_y0 = 0;
};

class Filter {
 public:
  virtual ~Filter() = default;
  virtual std::string to_string() const = 0;
  /// Called once per texture before rendering (builds what the filter needs, e.g. OIIO's file).
  virtual void prepare(const Texture&) {}
  /// Fills `out` inside `tile`. Pixels whose query is invalid get transparent black.
  virtual void render(const Texture& texture, const ScreenMap& map, const Tile& tile, TileOutput out,
                      FilterStats& stats) const = 0;
  /// One lookup at texture point `u` with Jacobian `jacobian` (the map taken as affine around it).
  /// For tests and probes; renderers use `render`.
  virtual Rgba lookup(const Texture& texture, const Vec2& u, const Mat2& jacobian) const;
};

/// An affine ScreenMap u = u0 + J (x - x0): what `Filter::lookup` renders one pixel through.
class AffineMap : public ScreenMap {
 public:
  AffineMap(const Vec2& x0, const Vec2& u0, const Mat2& jacobian) : m_x0(x0), m_u0(u0), m_j(jacobian) {}
  void map_span(int y, int x0, int x1, TexelQuery* out) const override;
  bool map_point(const Vec2& x, Vec2* u) const override;

 private:
  Vec2 m_x0, m_u0;
  Mat2 m_j;
};

}  // namespace splat
