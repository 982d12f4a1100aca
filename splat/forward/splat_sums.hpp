#pragma once
/// The splatter's per-pixel sums and the adds of one splat into them (docs/design.md section 5, step 4):
/// sum w c, sum w, sum w n, sum w d and the count of splats that contributed, where w is the
/// splat's kernel weight at the pixel times its scale, and the pixel passes the depth test.

#include <cstddef>
#include <cstdint>

#include "core/base/cpu_dispatch.hpp"

namespace splat {

/// Pixels a block of the blocked sums.
constexpr int kSumBlock = 8;

/// Where channel c of pixel x lies in a row of a blocked sum of `channels` channels: the row's
/// whole blocks of 8 pixels hold their 8 values of channel 0, then of channel 1, and so on (a
/// vector register per channel), and the pixels past the last whole block do the same with as
/// many values as there are pixels. A row takes the bytes of `width` pixels of `channels`
/// floats, as interleaved pixels do, so the sums live in the result's own arrays and
/// unblock_row() turns a row back into pixels in place.
inline int blocked_offset(int x, int c, int channels, int width) {
  const int whole = width / kSumBlock * kSumBlock;
  if (x < whole) return (x / kSumBlock * channels + c) * kSumBlock + x % kSumBlock;
  return whole * channels + c * (width - whole) + (x - whole);
}

/// The sums of every pixel while splats come in, in the result's own arrays, so a render holds
/// one set of per-pixel buffers: color = sum w c, weight = sum w, normal = sum w n, depth =
/// sum w d until the splatter divides. Color and normal are blocked (blocked_offset): a splat's
/// row adds to 8 pixels of a channel with one vector (pixel by interleaved pixel, each of the
/// four channels took a shuffle and a store), and unlike whole rows of one channel, which put
/// the channels of a pixel a multiple of 4 KB apart at widths such as 1024 and so in one set
/// of the L1 cache, a block keeps a pixel's channels within 128 bytes.
/// Count, normal and depth are kept only when asked for (SplatOptions): null otherwise.
struct Sums {
  float* wc;  ///< blocked sum w c, 4 channels
  float* w;
  uint8_t* landed;  ///< 1 where a splat contributed
  uint32_t* count;
  float* wn;  ///< blocked sum w n, 3 channels
  float* wd;
  float* z;  ///< fuzzy: the depth of the surface kept; else null
  const float* visible;
  /// The pixels held: `width` columns from image column x0, rows from y0 (the whole image, or a
  /// window's tiles: x0 a multiple of a tile, so a block of 8 is one in the image's grid too).
  /// Every pixel (x, y) below is in the image's coordinates.
  int x0, y0, width;

  size_t index(int x, int y) const { return static_cast<size_t>(y - y0) * width + (x - x0); }
  float* color(int c, int x, int y) const {
    return wc + index(x0, y) * 4 + blocked_offset(x - x0, c, 4, width);
  }
  float* normal(int c, int x, int y) const {
    return wn + index(x0, y) * 3 + blocked_offset(x - x0, c, 3, width);
  }
};

/// What one splat adds: its color and normal, and the depth test against the mesh's depth pass
/// (`visible`): a pixel with a depth d > 0 counts only if |d - v| <= tol v, or, where nothing
/// is seen (v not finite), unless `coverage`. v is the visible depth negated for a splat of a
/// sheet's `back` (FaceMap::back): the visible depth is negative where a back is seen, so a splat
/// counts only where the pixel sees its side of a sheet, and v < 0 fails the test.
struct SplatAdd {
  float r, g, b, a;
  float nx, ny, nz;
  bool depth_test = false, coverage = false;
  float tol = 0;
  bool back = false;
};

/// Adds pixel (x, y)'s w c, w, w n, w d and count: the definition, without the depth test (the
/// rows', or the fuzzy z-buffer's, decides first).
inline void add_pixel(const Sums& sums, int x, int y, float w, float d, const SplatAdd& s) {
  *sums.color(0, x, y) += w * s.r, *sums.color(1, x, y) += w * s.g, *sums.color(2, x, y) += w * s.b,
      *sums.color(3, x, y) += w * s.a;
  const size_t i = sums.index(x, y);
  sums.w[i] += w;
  sums.landed[i] = 1;
  if (sums.wn)
    *sums.normal(0, x, y) += w * s.nx, *sums.normal(1, x, y) += w * s.ny, *sums.normal(2, x, y) += w * s.nz;
  if (sums.wd) sums.wd[i] += w * d;
  if (sums.count) ++sums.count[i];
}

/// Sets pixel (x, y)'s sums to zero (the fuzzy z-buffer, where a nearer surface arrives). `landed`
/// stays: the nearer splat's add follows.
inline void clear_pixel(const Sums& sums, int x, int y) {
  for (int c = 0; c < 4; ++c) *sums.color(c, x, y) = 0;
  if (sums.wn)
    for (int c = 0; c < 3; ++c) *sums.normal(c, x, y) = 0;
  const size_t i = sums.index(x, y);
  sums.w[i] = 0;
  if (sums.count) sums.count[i] = 0;
  if (sums.wd) sums.wd[i] = 0;
}

/// One splat's part in a tile: rows y0 to y0 + rows - 1, row r's pixels [xa[r], xb[r]) (none
/// if xb[r] <= xa[r]), whose kernel weights and depths (0: none) are weight[k] and depth[k],
/// one row after the other. A build may read them up to 8 past the last.
struct SplatRows {
  int y0, rows;
  const int16_t *xa, *xb;
  const float *weight, *depth;
};

/// Adds the splat's rows with its weights times scale. Each sum gets the scalar definition's
/// value bit for bit (add_rows_scalar): a pixel with weight 0, or failing the depth test, adds
/// selected zeros, which change no sum (a sum starts at +0, and a round-to-nearest sum of
/// nonzero terms is never -0). Only the pixels of whole blocks that hold the rows' pixels are
/// written, and a tile (64 pixels wide, from a multiple of 64) owns its blocks. Where the CPU has
/// AVX2 (picked when the program loads), a block a step; elsewhere half a block, in SSE2.
using AddRowsFn = void (*)(const Sums&, const SplatRows&, float scale, const SplatAdd&);
extern const CpuDispatch<AddRowsFn> add_rows_builds;  ///< portable and AVX2
inline void add_rows(const Sums& sums, const SplatRows& rows, float scale, const SplatAdd& s) {
  add_rows_builds.active()(sums, rows, scale, s);
}
void add_rows_portable(const Sums& sums, const SplatRows& rows, float scale, const SplatAdd& s);

/// The definition, a pixel at a time.
void add_rows_scalar(const Sums& sums, const SplatRows& rows, float scale, const SplatAdd& s);

/// Turns a row of a blocked sum of `channels` channels into `width` interleaved pixels of
/// `channels` floats, in place; scratch holds channels * width floats.
void unblock_row(float* row, int width, int channels, float* scratch);

}  // namespace splat
