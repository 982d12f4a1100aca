/// The batched single-precision splat setup (splat_prepare_batch.hpp) against prepare() in
/// double, its oracle: on random splats of a receding face, the same clips and exact maps, and
/// boxes, clip axes and polygons within single precision's rounding.

#include <doctest/doctest.h>

#include <random>

#include "core/filters/kernel_jsinc.hpp"
#include "splat/forward/splat_prepare_batch.hpp"

using namespace splat;
using namespace splat::splatting;

TEST_SUITE_BEGIN("unit");

TEST_CASE("the batched float splat setup agrees with prepare in double") {
  const JsincKernel kernel{std::make_shared<WindowedSinc>(2.0, Window::lanczos)};
  // A plane seen at a slant: level-0 texels (s, t) to the screen, with depth rising across it.
  FaceMap m;
  m.to_screen << 0.9, 0.25, 40, -0.1, 0.6, 30, 0.0008, 0.0019, 1.2;
  m.to_texture = m.to_screen.inverse();
  m.has_depth = true, m.near = 0.01;
  const std::vector<FaceMap> maps = {m};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> texel_at(0, 900), unit(-1, 1), stretch(0.2, 6);
  constexpr int kSplats = 4000;
  std::vector<Splat> splats(kSplats);
  for (Splat& s : splats) {
    s.texel = rng() % 3 == 0 ? 2.0f : 1.0f;
    s.u = static_cast<float>(std::floor(texel_at(rng) / s.texel) + 0.5);
    s.v = static_cast<float>(std::floor(texel_at(rng) / s.texel) + 0.5);
    const Vec3 x = m.to_screen * Vec3(s.u * s.texel, s.v * s.texel, 1);
    s.x = static_cast<float>(x.x() / x.z()), s.y = static_cast<float>(x.y() / x.z());
    // J: a rotation times an anisotropic scale, so most footprints are clipped
    const double angle = 3.14159 * unit(rng), a = stretch(rng), b = stretch(rng);
    s.j11 = static_cast<float>(a * std::cos(angle)), s.j12 = static_cast<float>(-b * std::sin(angle));
    s.j21 = static_cast<float>(a * std::sin(angle)), s.j22 = static_cast<float>(b * std::cos(angle));
    s.face = 0;
  }
  int clipped = 0, same_box = 0, same_spans = 0;
  double worst_axis = 0, worst_h2 = 0, worst_corner = 0;
  for (int i = 0; i < kSplats; i += batch::kWidth) {
    const Splat* batch_splats[batch::kWidth];
    JsincKernel::Footprint fps[batch::kWidth];
    const JsincKernel::Footprint* fp_of[batch::kWidth];
    for (int l = 0; l < batch::kWidth; ++l) {
      const Splat& s = splats[i + l];
      Mat2 j;
      j << s.j11, s.j12, s.j21, s.j22;
      fps[l] = kernel.footprint(j), fp_of[l] = &fps[l], batch_splats[l] = &s;
    }
    Prepared<JsincKernel> fast[batch::kWidth];
    Prepared<JsincKernel>* into[batch::kWidth];
    for (int l = 0; l < batch::kWidth; ++l) into[l] = &fast[l];
    prepare_batch(kernel, batch_splats, fp_of, batch::kWidth, maps, SplatSupport::footprint, 4.0, 4096, 4096,
                  into);
    for (int l = 0; l < batch::kWidth; ++l) {
      Prepared<JsincKernel> exact;
      prepare(kernel, *batch_splats[l], maps, SplatSupport::footprint, 4.0, 4096, 4096, exact, fps[l]);
      const Prepared<JsincKernel>& f = fast[l];
      REQUIRE(f.clip == exact.clip);
      clipped += f.clip;
      CHECK(f.exact);
      for (int c = 0; c < 3; ++c) {  // the exact map: the same double arithmetic, rounded once
        CHECK(f.rs[c] == exact.rs[c]);
        CHECK(f.rt[c] == exact.rt[c]);
        CHECK(f.rw[c] == exact.rw[c]);
      }
      CHECK(f.det == exact.det);
      if (f.clip) {
        worst_axis =
            std::max({worst_axis, double(std::abs(f.e2x - exact.e2x)), double(std::abs(f.e2y - exact.e2y))});
        worst_h2 = std::max(worst_h2, double(std::abs(f.h2 - exact.h2) / exact.h2));
      }
      const Box &a = f.box, &b = exact.box;
      CHECK(std::abs(a.x0 - b.x0) <= 1);
      CHECK(std::abs(a.x1 - b.x1) <= 1);
      CHECK(std::abs(a.y0 - b.y0) <= 1);
      CHECK(std::abs(a.y1 - b.y1) <= 1);
      same_box += a.x0 == b.x0 && a.x1 == b.x1 && a.y0 == b.y0 && a.y1 == b.y1;
      if (f.n == exact.n) {
        ++same_spans;
        for (int k = 0; k < f.n; ++k)
          worst_corner = std::max({worst_corner, double(std::abs(f.qx[k] - exact.qx[k])),
                                   double(std::abs(f.qy[k] - exact.qy[k]))});
      }
    }
  }
  // Most of these footprints are rotated and anisotropic: the clip is the common case here.
  CHECK(clipped > kSplats / 2);
  CHECK(worst_axis < 1e-5);
  CHECK(worst_h2 < 1e-5);
  // A box's edge moves only where a corner lies within rounding of a pixel center's half.
  CHECK(same_box >= kSplats * 999 / 1000);
  CHECK(same_spans >= kSplats * 999 / 1000);
  CHECK(worst_corner < 2e-3);
  MESSAGE("clipped " << clipped << ", same boxes " << same_box << ", same spans " << same_spans << " of "
                     << kSplats << "; axis " << worst_axis << ", h2 " << worst_h2 << ", corner "
                     << worst_corner << " px");
}
