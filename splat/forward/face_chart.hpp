#pragma once
/// A face's chart for forward sampling (docs/forward.md, "Every scale"): its corners in level-0
/// texels, from its UVs or, for a uniform texture, from a chart of its own scaled to the screen;
/// and whether a face is turned away whole. Internal to the surface sampling.

#include <cstddef>

#include "mesh/camera/camera.hpp"
#include "splat/scene/scene_objects.hpp"

namespace splat::sampling {

// True if a face with world corners p is turned away from the eye, with a margin: on a closed
// mesh every sample emit() would make of it is then culled, as back-facing (or as behind the
// near plane, where it crosses that). n . (eye - x) is the same at every point x of the face's
// plane (n is normal to it), so the corners' values differ from a sample's only by rounding; the
// margin is far above that, and a face within it (near edge-on) is left to the per-sample tests.
// A mesh wound inside out (inward_wound) has its faces' fronts on the other side.
bool turned_away(const Camera& camera, const Vec3 (&p)[3], bool inside_out);

// Whether the eye sees the back of a face's sheet: the normal of its winding p, turned where the
// sheet's orientation runs against it (`flipped`, sheet_flips), points away from the eye. The
// forward depth test counts a splat only where the depth pass sees the same side of a sheet: a
// thin part's back lies within the relative depth tolerance of its front. Taken at the face's
// centroid, one value for the face's samples and for the pixels that see it; a face within
// about 3 degrees of edge-on is a front.
bool sees_back(const Camera& camera, const Vec3 (&p)[3], bool flipped);

// Whether a texture's faces take a chart of their own: a uniform texture under clamp or wrap
// has its one value at every point, so where its UVs put a face does not matter, and any
// affine chart of the face samples it alike. Neither UVs spanning thousands of repeats nor
// degenerate ones (every corner at one UV, as a constant material's may be) then change the
// samples.
bool own_chart(const Texture& texture);

// Whether the texture repeats along both axes (wrap or mirror): then a pyramid's top of one texel
// holds the value of every texel of every coarser level too.
bool repeats(const Texture& texture);

// A uniform face's chart: the world plane of the two axes its normal leans least on
// (triplanar), each axis scaled by the power of two nearest the geometric mean of the pixels a
// world unit at its corners, so a texel spans about a pixel along it. Where that varies by at
// most 2 times over the face its level-0 lattice is about one sample a covered pixel (`single`,
// sampled by rows where the face lies within the view grown by 64 px, `in_view`, else walked
// with its squares off screen culled), also on a grazing face, where square cells would be
// foreshortened to several a pixel. Coplanar faces whose scales round alike share one lattice
// and one map of their plane, so their weights agree across their edges, as a chart of each
// face's own (its screen image, say) would not: two affine maps of one plane differ off their
// common edge. A face across the near plane keeps 1024 texels a world unit, and one whose scale
// varies more takes the level of detail on its scaled chart (uniform_level), so the far part of
// a face to the horizon is not sampled at its near part's density.
struct OwnChart {
  int a = 0, b = 2;        ///< the world axes kept
  Vec2 scale{1024, 1024};  ///< texels a world unit along each
  bool scaled = false;     ///< scaled to the screen (every corner in front)
  bool single = false;     ///< its texels' images vary by at most 2 times: level 0 alone
  bool in_view = false;    ///< and within the view: sampled by rows
  int extent = 0;          ///< the level of one square holding the face (a walk's start)
};
OwnChart own_chart_of(const TriangleMesh& mesh, const Camera& camera, size_t f);

// Face f's corners in level-0 texels (its UVs', or its own chart's) and T = dp/du.
// Returns the own chart, or a default one (OwnChart::single false) for a texture's UVs.
OwnChart face_chart(const SceneObject& object, const Camera& camera, size_t f, Vec2 (&u)[3],
                    Eigen::Matrix<double, 3, 2>* tangent);

}  // namespace splat::sampling
