/// `jinc` against the better peer of every cell (docs/filters.md, "jinc"): the gratings of
/// docs/design.md section 7 measured through the renderer, gain at 0.15 .. 0.45 cycles per output
/// pixel and aliasing residual at 0.6 .. 0.9, on the eight cases of the peers' table. A cell is
/// won when |1 - gain| is at most the better peer's plus 0.005 (so an overshoot counts against
/// it) and the residual at most the better peer's plus 0.005. Also the hand-over to Lanczos-3, the
/// forward splat, and the turned support that jinc's splats share with jsinc-aniso's.

#include <doctest/doctest.h>

#include <array>
#include <optional>

#include <fmt/format.h>

#include "core/filters/filter_registry.hpp"
#include "core/filters/kernel_filter.hpp"
#include "core/filters/kernel_jinc.hpp"
#include "splat/render/render_scene.hpp"
#include "splat/scene/scene.hpp"
#include "splat/studies/grating_measure.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

namespace {

constexpr std::array<double, 4> kPass = {0.15, 0.25, 0.35, 0.45};
constexpr std::array<double, 3> kStop = {0.6, 0.75, 0.9};
constexpr double kSlack = 0.005;

struct PeerRow {
  const char* peer;
  std::array<double, 4> gain;
  std::optional<std::array<double, 3>> residual;
};

struct GratingCase {
  const char* name;
  Mat2 map;        ///< u = map x
  Vec2 direction;  ///< of the output grating
  std::vector<PeerRow> peers;
};

Vec2 at_degrees(double a) {
  return {std::cos(a * M_PI / 180), std::sin(a * M_PI / 180)};
}

// oiiotool --warp (Lanczos-3 scaled by J) and ImageMagick -distort Perspective (cylindrical EWA,
// Robidoux) on the same gratings, as the table gives them. On the rotated 4:1 rows
// oiiotool measured here gives other figures than the (1.002 1.010 1.013 0.975 | 0.766
// 0.407 0.105 along, 1.026 0.705 0.106 0.000 across; examples/python/peer_gratings.py): both are
// kept, so each cell is held to the stricter.
std::vector<GratingCase> cases() {
  const Mat2 aniso = anisotropic_map(4, 1, 30);
  using R = std::array<double, 3>;
  return {
      {"scale 1, 0 deg",
       Mat2::Identity(),
       at_degrees(0),
       {{"oiiotool", {1.000, 1.000, 1.000, 1.000}, {}}, {"ImageMagick", {1.000, 0.999, 0.998, 0.998}, {}}}},
      {"scale 1, 30 deg",
       Mat2::Identity(),
       at_degrees(30),
       {{"oiiotool", {1.000, 1.000, 1.000, 1.000}, {}}, {"ImageMagick", {0.995, 0.970, 0.907, 0.810}, {}}}},
      {"minify 2, 0 deg",
       2 * Mat2::Identity(),
       at_degrees(0),
       {{"oiiotool", {1.006, 1.012, 0.929, 0.675}, R{0.180, 0.011, 0.005}},
        {"ImageMagick", {0.979, 0.915, 0.785, 0.594}, R{0.282, 0.073, 0.003}}}},
      {"minify 2, 30 deg",
       2 * Mat2::Identity(),
       at_degrees(30),
       {{"oiiotool", {1.005, 1.018, 0.996, 0.860}, R{0.428, 0.066, 0.008}},
        {"ImageMagick", {0.979, 0.915, 0.784, 0.592}, R{0.279, 0.073, 0.006}}}},
      {"minify 3.3, 0 deg",
       3.3 * Mat2::Identity(),
       at_degrees(0),
       {{"oiiotool", {1.006, 1.011, 0.929, 0.675}, R{0.179, 0.009, 0.003}},
        {"ImageMagick", {0.979, 0.917, 0.788, 0.596}, R{0.281, 0.072, 0.005}}}},
      {"minify 3.3, 30 deg",
       3.3 * Mat2::Identity(),
       at_degrees(30),
       {{"oiiotool", {1.005, 1.017, 0.996, 0.861}, R{0.427, 0.066, 0.008}},
        {"ImageMagick", {0.979, 0.917, 0.788, 0.596}, R{0.282, 0.072, 0.005}}}},
      {"rotated 4:1, along",
       aniso,
       at_degrees(30),
       {{"oiiotool", {1.003, 1.011, 1.009, 0.951}, R{0.678, 0.291, 0.039}},
        {"oiiotool (here)", {1.002, 1.010, 1.013, 0.975}, R{0.766, 0.407, 0.105}},
        {"ImageMagick", {0.979, 0.917, 0.788, 0.596}, R{0.281, 0.072, 0.006}}}},
      {"rotated 4:1, across",
       aniso,
       at_degrees(120),
       {{"oiiotool", {1.018, 0.532, 0.027, 0.000}, {}},
        {"oiiotool (here)", {1.026, 0.705, 0.106, 0.000}, {}},
        {"ImageMagick", {0.979, 0.917, 0.788, 0.596}, {}}}},
  };
}

// The best peer's |1 - gain| at pass frequency k, its residual at stop frequency k.
double best_gain_error(const GratingCase& c, size_t k) {
  double best = 1e30;
  for (const PeerRow& p : c.peers) best = std::min(best, std::abs(1 - p.gain[k]));
  return best;
}
double best_residual(const GratingCase& c, size_t k) {
  double best = 1e30;
  for (const PeerRow& p : c.peers) best = std::min(best, (*p.residual)[k]);
  return best;
}

// The filter's row of the table, with a '*' at every cell it loses; the number of cells won.
std::pair<std::string, int> row(const std::string& spec, const GratingCase& c, bool forward = false) {
  std::string line = fmt::format("{:<20} {:<12}", c.name, spec);
  int won = 0;
  for (size_t k = 0; k < kPass.size(); ++k) {
    const double g = measure_grating(spec, c.map, kPass[k] * c.direction, forward).gain;
    const bool win = std::abs(1 - g) <= best_gain_error(c, k) + kSlack;
    won += win;
    line += fmt::format(" {:.3f}{}", g, win ? " " : "*");
  }
  if (c.peers.front().residual) {
    line += " |";
    for (size_t k = 0; k < kStop.size(); ++k) {
      const double r = measure_grating(spec, c.map, kStop[k] * c.direction, forward).residual;
      const bool win = r <= best_residual(c, k) + kSlack;
      won += win;
      line += fmt::format(" {:.3f}{}", r, win ? " " : "*");
    }
  }
  return {line, won};
}

int cell_count(const GratingCase& c) {
  return static_cast<int>(kPass.size() + (c.peers.front().residual ? kStop.size() : 0));
}

}  // namespace

TEST_CASE("jinc wins every cell of the peers' grating table") {
  int cells = 0, jinc_won = 0;
  for (const GratingCase& c : cases()) {
    cells += cell_count(c);
    // The separable kernels beside it, printed for the table of docs/filters.md.
    for (const char* other : {"jsinc", "jsinc-aniso"}) MESSAGE(row(other, c).first);
    const auto [line, won] = row("jinc", c);
    MESSAGE(line);
    CAPTURE(line);
    CHECK(won == cell_count(c));
    jinc_won += won;
  }
  CHECK(cells == 47);
  CHECK(jinc_won == cells);
}

TEST_CASE("the separable kernels alias at 30 degrees where jinc does not") {
  // The reason for the radial kernel (a square pass band's corner), so the table's contrast
  // is held: at minification 2 and 30 degrees, 0.6 cycles per pixel.
  const Vec2 f = 0.6 * at_degrees(30);
  const double jinc = measure_grating("jinc", 2 * Mat2::Identity(), f).residual;
  for (const char* separable : {"jsinc", "jsinc-aniso"}) {
    CAPTURE(separable);
    CHECK(measure_grating(separable, 2 * Mat2::Identity(), f).residual > 0.40);
  }
  CHECK(jinc < 0.20);
}

TEST_CASE("jinc's hand-over to Lanczos-3 has no seam in the response") {
  // Gain at 0.35 and 0.45 cycles per pixel under minification m from 1.02 to 1.6, stepping
  // across the hand-over (1 to 1.5): it rises from Lanczos-3's to the jinc's without a step
  // larger than the ramp's own (0.05 at the steepest, per step of 0.02).
  for (const double angle : {0.0, 30.0}) {
    CAPTURE(angle);
    double last35 = 0, last45 = 0;
    for (double m = 1.02; m <= 1.6; m += 0.02) {
      const double g35 = measure_grating("jinc", m * Mat2::Identity(), 0.35 * at_degrees(angle)).gain;
      const double g45 = measure_grating("jinc", m * Mat2::Identity(), 0.45 * at_degrees(angle)).gain;
      if (last35 > 0) {
        CAPTURE(m);
        CHECK(std::abs(g35 - last35) < 0.05);
        CHECK(std::abs(g45 - last45) < 0.05);
      }
      last35 = g35, last45 = g45;
    }
    // The ends: Lanczos-3 interpolating just past unit scale, the jinc past the hand-over.
    CHECK(last45 == doctest::Approx(0.982).epsilon(0.01));
  }
}

TEST_CASE("jinc interpolates at unit scale and under magnification, and is radial past the hand-over") {
  const auto filter = make_filter("jinc", "test");
  const JincKernel& k = dynamic_cast<const KernelFilter<JincKernel>&>(*filter).kernel();
  Mat2 turn;
  turn << std::cos(0.5), -std::sin(0.5), std::sin(0.5), std::cos(0.5);
  for (const Mat2& j : {Mat2(Mat2::Identity()), Mat2(0.4 * Mat2::Identity()), Mat2(turn), Mat2(0.7 * turn)}) {
    CAPTURE(to_string(j));
    const auto fp = k.footprint(j);
    CHECK(fp.t == 0.0f);
    double off_lattice = 0;
    for (int i = -3; i <= 3; ++i)
      for (int m = -3; m <= 3; ++m)
        if (i || m) off_lattice = std::max(off_lattice, std::abs(double(k.weight(fp, float(i), float(m)))));
    CHECK(off_lattice < 1e-6);
    CHECK(k.weight(fp, 0, 0) > 0.99f);
  }
  // Past the hand-over: the same weight at every offset of one ellipse's radius, whatever the turn.
  const Mat2 j = anisotropic_map(3, 2, 40);
  const auto fp = k.footprint(j);
  CHECK(fp.t == 1.0f);
  const PrincipalFootprint p = principal_footprint(j);
  double lo = 1e30, hi = -1e30;
  for (int a = 0; a < 360; a += 10) {
    const double ang = a * M_PI / 180;
    const Vec2 du = 1.7 * (p.s1 * std::cos(ang) * p.e1 + p.s2 * std::sin(ang) * p.e2);
    const double w = k.weight(fp, static_cast<float>(du.x()), static_cast<float>(du.y()));
    lo = std::min(lo, w), hi = std::max(hi, w);
  }
  CHECK(hi - lo < 1e-5 * std::abs(hi) + 1e-7);
  // The profile: jinc(x) = 2 J1(pi x) / (pi x), its first zero at 1.2197.
  CHECK(jinc(0) == 1.0);
  CHECK(std::abs(jinc(1.2196698912665045)) < 1e-12);
  CHECK(jinc(0.5) == doctest::Approx(0.7217).epsilon(1e-3));
}

TEST_CASE("jinc's forward splat keeps the backward gather's response") {
  // The same kernel splatted: the forward grating at minification 2 and 30 degrees.
  const Mat2 m = 2 * Mat2::Identity();
  const GratingMeasure pass = measure_grating("jinc", m, 0.35 * at_degrees(30), true);
  const GratingMeasure stop = measure_grating("jinc", m, 0.6 * at_degrees(30), true);
  MESSAGE(fmt::format("jinc forward, minify 2 at 30 deg: gain(0.35) {:.3f}, residual(0.6) {:.3f}", pass.gain,
                      stop.residual));
  CHECK(pass.gain == doctest::Approx(1.0).epsilon(0.02));
  CHECK(stop.residual < 0.20);
}

TEST_CASE("turned kernels splat their turned support: nothing lands in the sky above a sphere's pole") {
  // occlusion at 512^2: the sphere's top (its pole faces, seen at a graze, with thin diagonal
  // footprints) ends at row 80. Splatting a footprint's bounding box, the exact face map took
  // its far corners past the pole's tangent plane: 160 to 640 splats on every pixel of row 10
  // (weight ~0.005, painted grey by normalize) for jinc and jsinc-aniso:radius=6.
  const Scene s = load_scene(std::string(SPLAT_SOURCE_DIR) + "/scenes/occlusion.json", {});
  for (const char* spec : {"jinc", "jsinc-aniso:radius=6"}) {
    CAPTURE(spec);
    SceneRenderOptions o;
    o.filter_spec = spec;
    o.quiet = true;
    const SceneRender r = render_scene(s, Mapping::forward, o);
    const int w = r.color.width();
    uint64_t splats = 0;
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < w; ++x) splats += r.count[static_cast<size_t>(y) * w + x];
    CHECK(splats == 0);
    CHECK(r.color.at(w / 2, 10).r == 0.0f);  // the black background
  }
}

TEST_CASE("jsinc-aniso's forward leaves torus-checker's background untouched at 160 x 120") {
  // The same flaw at the default radius: the bounding boxes of the torus's grazing footprints
  // put 9,600 to 11,500 splats on each 10 x 10 corner of the frame, and normalize painted them.
  const Scene s = load_scene(std::string(SPLAT_SOURCE_DIR) + "/scenes/torus-checker.json",
                             {"camera.width=160", "camera.height=120"});
  SceneRenderOptions o;
  o.filter_spec = "jsinc-aniso";
  o.quiet = true;
  const SceneRender r = render_scene(s, Mapping::forward, o);
  uint64_t corners = 0;
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x)
      for (const auto& [cx, cy] : {std::pair{x, y}, {159 - x, y}, {x, 119 - y}, {159 - x, 119 - y}})
        corners += r.count[static_cast<size_t>(cy) * 160 + cx];
  CHECK(corners == 0);
}

TEST_SUITE_END();
