#pragma once
/// The forward splatter (docs/design.md section 5, steps 3-5). Each splat k, at screen position x_k with
/// Jacobian J_k = du/dx there, adds w_k(x) = rho(J_k (x - x_k); J_k) to every pixel of the screen
/// bounding box of its support: sum w c, sum w, sum w n, and a count. rho is the registry's
/// texture-space kernel, normalized to integrate to 1 over texture space, so inside a surface
/// the weights of the texel lattice sum to about 1 at every pixel (EWA splatting's 1/|J^-1|).
/// The kernel is evaluated at u(x) - u_k with the face's exact map u(x), not at J (x - x_k): the
/// two agree to first order, but only the exact one keeps a texel just in front of the camera
/// (where a texel spans millions of pixels to first order) from painting the whole view.
/// Splats are binned into screen tiles; each tile accumulates its splats in their global order,
/// so the result is bitwise identical for any thread count.

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/base/huge_pages.hpp"
#include "core/filters/filter.hpp"
#include "core/geometry/pixel_window.hpp"
#include "core/image/image.hpp"
#include "splat/scene/render_policies.hpp"

namespace splat {

struct Splat {
  float x, y;                ///< screen position, pixels
  float j11, j12, j21, j22;  ///< J = du/dx, texels (of the sample's level) per pixel
  Rgba color;
  float nx, ny, nz;  ///< world normal of the sample
  int32_t face;      ///< index into the face maps, -1: none (the local affine map, no depth)
  float u, v;        ///< the texel center, in texels of the sample's level
  float texel;       ///< the level's texel size in level-0 texels (2^L)
  /// The sample's share of its point where two pyramid levels are blended (the level of detail,
  /// docs/forward.md): its weights are scaled by it, so the two levels' lattices sum to 1 there.
  float share = 1;
};

/// Splats live in huge pages: millions of them, written once (page faults were a fifth of the
/// forward render with plain vectors).
using SplatList = std::vector<Splat, HugePageAllocator<Splat>>;

/// The exact map of a face (or of a warp) from the screen to level-0 texels: (s, t, w) =
/// to_texture (x, y, 1), u = (s, t) / w. For a mesh face (Eq. 1, M^-1 with the corners' UVs)
/// w = 1 / depth, affine on screen.
struct FaceMap {
  Mat3 to_texture, to_screen;  ///< to_screen = to_texture^-1
  bool has_depth = true;
  /// With a depth: the camera's near plane. A splat's support is cut to the part of the face's
  /// plane at least this deep, as the rasterizer cuts the faces.
  double near = 0;
  /// A mesh face's own image, its corners' screen triangle (pixels), where it lies wholly in
  /// front of the camera; else none. A splat's support is cut to it grown by the kernel's
  /// reach (docs/forward.md, "Splats stay near their surface"): a texel of a sliver UV triangle
  /// spans hundreds of pixels along the sliver, and its kernel would otherwise streak its color
  /// from the face to the image's border.
  bool has_image = false;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< with has_image: the bounding box
  /// The eye sees the back of the face's sheet (sees_back): its splats count only where the
  /// depth pass sees a sheet's back too (its visible depth negative there).
  bool back = false;
  double edge[3][3] = {};  ///< with has_image: its edges a x + b y + c >= 0 inside, |(a, b)| = 1
};

/// mesh_depth: a splat counts at a pixel within depth_tolerance of the depth pass there, or where
/// nothing is seen (spill past silhouettes: the paper's leakage). coverage: the same, but never
/// where nothing is seen, i.e. splats clipped to the mesh's coverage (a remedy beyond the paper).

/// Which screen pixels a splat reaches. `kernel`: the kernel's whole texture-space support. For
/// `jsinc` that is an axis-aligned box sized by the footprint's bounding box (Eq. 3), which for
/// a rotated anisotropic footprint reaches far along the magnified direction: each texel paints
/// a long streak, and at a silhouette the streaks leak far into the background. `footprint`
/// (default) clips jsinc's support across the footprint's major axis e1 to the footprint's own
/// aspect, |du . e2| <= sqrt(2) reach_e1 max(s2, 1) / max(s1, 1), and rescales the splat so its
/// weights still sum to 1 / |det J| over the pixel lattice. Isotropic and axis-aligned
/// footprints are left whole, so there the two agree.

struct SplatOptions {
  Visibility visibility = Visibility::mesh_depth;
  Normalization normalization = Normalization::normalize;
  double depth_tolerance = 0.02;  ///< relative: |d_splat - d_visible| <= tol d_visible
  float min_weight = 1e-3f;       ///< |sum w| below this is not divided by (guarded)
  SplatSupport support = SplatSupport::footprint;
  int threads = 0;
  /// The planes summed beside sum w c and sum w, for AOVs and shading: each costs its bytes a
  /// pixel (12, 4 and 4) and its adds at every pixel a splat reaches, so a render keeps only
  /// those it is asked for. Without them the result's normal, depth and count are empty.
  bool sum_normal = true, sum_depth = true, count = true;
  /// Not empty: only the screen tiles meeting this window are splatted (splat_frame), each whole
  /// and as in a render of the whole image, so the window's pixels are that render's. The sums,
  /// the result's planes and the visible depth hold that frame's pixels alone; past the window
  /// they are partial (a windowed render crops them away).
  PixelWindow window;
};

/// The pixels a splatter of a width x height image holds for `window`: the 64-pixel screen tiles
/// of the image that meet it (the whole image if it is empty).
PixelWindow splat_frame(const PixelWindow& window, int width, int height);

struct SplatResult {
  Image color;                  ///< per the normalization policy; alpha = coverage
  std::vector<float> weight;    ///< sum w
  std::vector<uint8_t> landed;  ///< 1 where a splat contributed (count > 0)
  std::vector<uint32_t> count;  ///< with SplatOptions::count: splats that contributed
  std::vector<Vec3f> normal;    ///< with sum_normal: normalized sum w n (0 where nothing landed)
  std::vector<float>
      depth;  ///< with sum_depth: sum w d / sum w over splats with a depth plane; +inf elsewhere
  std::vector<uint8_t> guarded_mask;  ///< 1 where splats landed but |sum w| was too small to divide
  uint64_t kernel_evaluations = 0, guarded = 0, out_of_view = 0;
  uint64_t clipped = 0;      ///< splats whose support `footprint` clipped
  uint64_t cut_to_face = 0;  ///< splats whose support reached past their face's image and was cut
};

/// Splats given in their global order, in as many calls to add() as suit the caller: a renderer
/// streams its samples through in waves, so it never holds all of them. Each wave is prepared,
/// binned into screen tiles and accumulated tile-parallel into one set of per-pixel sums, so the
/// result is the same, bit for bit, for any partition into waves and any thread count.
/// `maps` and `visible_depth` (the mesh's depth pass over splat_frame(options.window), +inf where
/// nothing is seen, negated where the pixel sees a sheet's back, FaceMap::back; used by mesh-depth
/// and coverage) are read, not copied: maps may grow entries between calls.
class Splatter {
 public:
  Splatter(const Filter& kernel_filter, const std::vector<FaceMap>& maps,
           const std::vector<float>& visible_depth, int width, int height, const SplatOptions& options);
  ~Splatter();
  /// The next splats, in order: the parts one after the other.
  void add(std::span<const std::span<const Splat>> parts);
  void add(const SplatList& splats);
  /// Divides the sums per the normalization policy (once; the splatter is spent).
  SplatResult finish(const Rgba& background);

  struct Impl;

 private:
  std::unique_ptr<Impl> m_impl;
};

/// All splats at once.
SplatResult splat_all(const Filter& kernel_filter, const SplatList& splats, const std::vector<FaceMap>& maps,
                      const std::vector<float>& visible_depth, int width, int height, const Rgba& background,
                      const SplatOptions& options);

/// True if the filter is made of one of the kernels of core/filters/kernels.hpp.
bool is_splattable(const Filter& filter);
/// Unless it is, a usage error at `where`: "'SPEC' is backward only; forward mapping splats
/// jsinc, ... or box".
void require_splattable(const Filter& filter, const std::string& spec, const std::string& where);

/// How far past its face's screen triangle a splat of this kernel reaches, in pixels (the splatter
/// cuts every splat of a face wholly in front of the camera to its triangle's bounding box grown
/// by this): a face whose grown box misses a window adds nothing to its pixels.
double splat_face_reach(const Filter& kernel_filter);
/// False if no splat of the face can add to the window's pixels: the face lies wholly in front
/// (has_image) and its box grown by face_reach misses the window. True for an empty window.
bool face_reaches_window(const FaceMap& map, double face_reach, const PixelWindow& window);

/// The filter's max_footprint (texels per pixel along the widest axis): forward mapping clamps
/// J to it (clamp_footprint), as backward mapping moves to a pyramid level.
double splat_max_footprint(const Filter& filter);

}  // namespace splat
