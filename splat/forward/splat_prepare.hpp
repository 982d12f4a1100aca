#pragma once
/// What a splat needs in every tile it reaches, computed once (docs/design.md section 5, step 3):
/// its support's screen box and polygon, its exact map, its clip and its mass, its cut to the
/// face. Internal to the splatter.

#include <vector>

#include "splat/forward/splat_weights.hpp"

namespace splat::splatting {

// Its sheet's side (FaceMap::back), and the cut to the face's image grown by the kernel's reach: p's box to
// the grown bounding box, its rows to the grown triangle (cut_span) where a corner of the box lies outside
// it. A cut splat that is also clipped has its mass measured over what it keeps, as any clip's: over the
// whole support it would evaluate a sliver's hundreds of pixels for the weight of a few.
template <class K>
void cut_to_face(const std::vector<FaceMap>& maps, const Splat& s, double face_reach, Prepared<K>& p) {
  p.cut = false;
  p.back = s.face >= 0 && maps[s.face].back;  // its side of the sheet, read with its map's image
  if (s.face < 0 || !maps[s.face].has_image) return;
  const FaceMap& m = maps[s.face];
  const Box near_face = near_face_box(m, face_reach);
  bool cut = near_face.x0 > p.box.x0 || near_face.y0 > p.box.y0 || near_face.x1 < p.box.x1 ||
             near_face.y1 < p.box.y1;
  for (int e = 0; e < 3; ++e) {
    p.edge[e][0] = static_cast<float>(m.edge[e][0]), p.edge[e][1] = static_cast<float>(m.edge[e][1]);
    p.edge[e][2] = static_cast<float>(m.edge[e][2] + face_reach);
    for (const double x : {p.box.x0 + 0.5, p.box.x1 - 0.5})
      for (const double y : {p.box.y0 + 0.5, p.box.y1 - 0.5})
        cut |= m.edge[e][0] * x + m.edge[e][1] * y + m.edge[e][2] + face_reach < 0;
  }
  if (!cut) return;
  p.cut = true;
  p.box = {std::max(p.box.x0, near_face.x0), std::max(p.box.y0, near_face.y0),
           std::min(p.box.x1, near_face.x1), std::min(p.box.y1, near_face.y1)};
}

// Into p, a slot of the batch's buffer reused from batch to batch (or a tile's own): written in
// place (a returned Prepared was a copy of its 200-odd bytes per splat), so the fields read
// without a flag set are reset first. fp is the footprint rough_box() computed; a splat its box
// found out of view never comes here.
template <class K>
void prepare(const K& kernel, const Splat& s, const std::vector<FaceMap>& maps, SplatSupport support,
             double face_reach, int width, int height, Prepared<K>& p, const typename K::Footprint& fp) {
  p.splat = &s;
  p.exact = p.depth = p.clip = false;
  p.e2x = 0, p.e2y = 1, p.h2 = 0, p.scale = 1, p.det = 1, p.n = 0;
  Mat2 j;
  j << s.j11, s.j12, s.j21, s.j22;
  p.fp = fp;
  const Vec2 h = kernel.half_extent(p.fp);
  const Mat2 a = j.inverse();  // A = J^-1, pixels per texel
  Polygon poly = texture_support(kernel, j, h, support, p);
  Vec2 reach(0, 0);  // the polygon's bounding box, for the near plane's quick test
  for (int vi = 0; vi < poly.n; ++vi) reach = reach.cwiseMax(poly.v[vi].cwiseAbs());
  // The screen bounding box of the support: exactly through the face map where the whole
  // support lies in front of the camera, else through A = J^-1 (first order).
  ScreenBounds exact;
  bool mapped = s.face >= 0;
  if (mapped) {
    const FaceMap& m = maps[s.face];
    if (m.has_depth && m.near > 0 && !cut_at_near_plane(m, s, reach, poly)) {
      p.box = {0, 0, 0, 0};
      return;
    }
    mapped = map_support(m, s, poly, p, exact);
  }
  // The first-order box bounds it too: beyond the face, a grazing face's plane runs on towards
  // its horizon, where u(x) creeps so slowly that the exact map would paint long streaks from a
  // plane the surface has already left. Near the sample the two boxes agree.
  ScreenBounds first_order;
  for (int vi = 0; vi < poly.n; ++vi) {
    const Vec2 x = Vec2(s.x, s.y) + a * poly.v[vi];
    first_order.add(x.x(), x.y());
    if (!p.exact) p.qx[vi] = static_cast<float>(x.x()), p.qy[vi] = static_cast<float>(x.y());
  }
  if (!p.exact) p.n = poly.n;
  ScreenBounds box = first_order;
  if (mapped)
    box = {std::max(exact.x0, first_order.x0), std::max(exact.y0, first_order.y0),
           std::min(exact.x1, first_order.x1), std::min(exact.y1, first_order.y1)};
  p.box = {first_pixel(box.x0), first_pixel(box.y0), end_pixel(box.x1), end_pixel(box.y1)};
  keep_spans(p, box);
  p.det = std::abs(j.determinant());
  cut_to_face(maps, s, face_reach, p);
  if (p.clip) p.scale = clipped_scale(kernel, p, width, height);
}

}  // namespace splat::splatting
