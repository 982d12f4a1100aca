/// The forward's level of detail (docs/forward.md): the two pyramid levels that bracket a
/// sample's continuous level share it, so the levels' lattices of kernels still sum to 1 where
/// they meet, and a plane to the horizon is sampled from the pyramid with its weight at 1.

#include <doctest/doctest.h>

#include <fmt/format.h>
#include <map>
#include <tuple>

#include "core/measure/metrics.hpp"
#include "helpers.hpp"
#include "splat/forward/splatter.hpp"
#include "splat/forward/surface_samples.hpp"
#include "splat/reference/reference.hpp"
#include "splat/render/interior_agreement.hpp"
#include "splat/render/render_scene.hpp"
#include "splat/scene/scene.hpp"
#include "splat/scene/scene_boundary.hpp"
#include "splat/scene/scene_objects.hpp"

using namespace splat;

TEST_SUITE_BEGIN("unit");

namespace {

const char* const kPlane = test::kSlantedPlane;

SceneRender render(const Scene& s, const std::string& filter, Mapping mapping) {
  SceneRenderOptions o;
  o.filter_spec = filter;
  o.quiet = true;
  return render_scene(s, mapping, o);
}

InteriorAgreement agreement(const Scene& s, const std::string& filter, const char* what) {
  const SceneRender f = render(s, filter, Mapping::forward), b = render(s, filter, Mapping::backward);
  const InteriorAgreement a = interior_agreement(f, b);
  MESSAGE(
      fmt::format("{}, {}: {} levels used ({} samples), forward vs backward {:.2f} dB over {} interior "
                  "px, weight within 0.05 of 1 on {:.2f}%, {} footprints clamped",
                  what, filter, f.stats["objects"][0]["samples_by_level"].dump(), f.stats["samples"].dump(),
                  a.psnr, a.pixels, 100 * a.weight_near_one, f.stats["objects"][0]["footprint_caps"].dump()));
  CHECK(f.stats["forward_pyramid_used"] == true);
  return a;
}

}  // namespace

TEST_CASE("the level of detail keeps ground-horizon's weight at 1 and agrees with backward inside") {
  // A 4096^2 checker to the horizon at 1024^2: at level 0 the footprints pass max_footprint in
  // the far rows, where clamped kernels leave gaps (94% of the interior within 0.05 of 1, and
  // pixels of weight 1e-3 that normalize blows up: -4.7 dB against backward).
  const Scene s = load_scene(std::string(SPLAT_SOURCE_DIR) + "/scenes/ground-horizon.json", {});
  const InteriorAgreement a = agreement(s, "jsinc", "ground-horizon");
  REQUIRE(a.pixels > 500'000);
  CHECK(a.weight_near_one >= 0.99);
  // Backward blurs the far rows across (its level follows the major axis), the forward less
  // (lod_level): they agree to 36.7 dB, and the next case shows which is nearer the truth.
  CHECK(a.psnr >= 36.0);
}

TEST_CASE("on ground-horizon the level of detail is nearer the supersampled reference inside than backward") {
  const Scene s = load_scene(std::string(SPLAT_SOURCE_DIR) + "/scenes/ground-horizon.json",
                             {"camera.width=512", "camera.height=512"});
  const SceneRender f = render(s, "jsinc", Mapping::forward), b = render(s, "jsinc", Mapping::backward);
  ReferenceOptions ro;
  ro.spp = 8;
  ro.quiet = true;
  const ReferenceRender ref = render_reference(s, ro);
  const std::vector<float> edge = depth_boundary_distance(b.depth, 512, 512);
  auto psnr_inside = [&](const Image& img) {
    double se = 0;
    size_t n = 0;
    for (size_t i = 0; i < edge.size(); ++i)
      if (std::isfinite(b.depth[i]) && edge[i] > 4)
        for (int c = 0; c < 3; ++c, ++n) se += std::pow(double(img.data()[i][c]) - ref.color.data()[i][c], 2);
    return psnr_from_mse(se / n);
  };
  const double forward = psnr_inside(f.color), backward = psnr_inside(b.color);
  MESSAGE(fmt::format("inside, against reference spp 8: forward {:.2f} dB, backward {:.2f} dB", forward,
                      backward));
  CHECK(forward >= backward);
}

TEST_CASE("levels blended across a plane: the weight stays within 0.05 of 1, as at level 0") {
  Scene s = parse_scene(nlohmann::json::parse(kPlane), "plane.json");
  s.render.forward_levels = ForwardLevels::pyramid;
  // The default budget: this plane's minified footprints stay below it, so no coarser level is
  // used, and its near rows' texels stay below the 2 px where the magnified levels start.
  const InteriorAgreement whole = agreement(s, "jsinc", "plane");
  CHECK(whole.weight_near_one >= 0.99);
  CHECK(whole.psnr >= 50.0);
  s.render.forward_levels = ForwardLevels::level0;
  const InteriorAgreement level0 =
      interior_agreement(render(s, "jsinc", Mapping::forward), render(s, "jsinc", Mapping::backward));
  CHECK(whole.psnr == doctest::Approx(level0.psnr).epsilon(1e-6));
  // A budget of 2 texels a pixel blends levels 0 to 2 across the plane. The pyramid's box
  // filter makes the image differ from level 0's (the zone plate's rings run to its Nyquist),
  // but not the weight sum.
  s.render.forward_levels = ForwardLevels::pyramid;
  for (const char* filter : {"jsinc:max_footprint=2", "jsinc-aniso:max_footprint=2"}) {
    const SceneRender f = render(s, filter, Mapping::forward);
    const auto levels = f.stats["objects"][0]["samples_by_level"];
    CHECK(levels.at(1).get<uint64_t>() > 1000);
    CHECK(levels.at(2).get<uint64_t>() > 100);
    const InteriorAgreement blended = interior_agreement(f, render(s, filter, Mapping::backward));
    MESSAGE(fmt::format("{}: levels {}, weight within 0.05 of 1 on {:.2f}% of {} px", filter, levels.dump(),
                        100 * blended.weight_near_one, blended.pixels));
    CHECK(blended.weight_near_one >= 0.99);
  }
}

TEST_CASE(
    "the two levels that bracket a point share it: a coarse sample's share and its children's sum to 1") {
  const SurfaceSamples samples = test::forward_samples(
      parse_scene(nlohmann::json::parse(kPlane), "plane.json"), "jsinc:max_footprint=2");
  // Each texel of each level is sampled once, with a share in (0, 1].
  std::map<std::tuple<float, float, float>, float> share;  // (texel, u, v) in level-0 texels
  size_t out_of_range = 0, twice = 0;
  for (const Splat& k : samples.splats) {
    out_of_range += !(k.share > 0.0f && k.share <= 1.0f);
    twice += !share.emplace(std::make_tuple(k.texel, k.u * k.texel, k.v * k.texel), k.share).second;
  }
  CHECK(out_of_range == 0);
  CHECK(twice == 0);
  // A sample of level L + 1 with a share below 1 covers four texels of level L, and the shares
  // of the parent and each child sum to 1 up to how much the level changes across the parent
  // (the magnified levels' pairs: test_every_scale.cpp).
  size_t pairs = 0;
  double worst = 0;
  for (const auto& [key, t] : share) {
    const auto [texel, u, v] = key;
    if (t >= 1.0f) continue;
    for (float du : {-0.25f, 0.25f})
      for (float dv : {-0.25f, 0.25f}) {
        const auto child = share.find(std::make_tuple(texel / 2, u + du * texel, v + dv * texel));
        if (child == share.end()) continue;
        ++pairs;
        worst = std::max(worst, std::abs(double(t) + child->second - 1));
      }
  }
  MESSAGE(fmt::format("{} samples, {} parent-child pairs sharing a point: shares sum to 1 within {:.3f}",
                      samples.splats.size(), pairs, worst));
  CHECK(pairs > 1000);
  CHECK(worst < 0.05);
}

TEST_CASE(
    "render.lod_footprint moves the levels' blend: fewer level-0 samples at 1 texel a pixel, the weight at "
    "1") {
  Scene s = parse_scene(nlohmann::json::parse(kPlane), "plane.json");
  const SceneRender by_default = render(s, "jsinc", Mapping::forward);
  CHECK(by_default.stats["lod_footprint"] == 8.0);  // max_footprint / 2
  s.render.lod_footprint = 1;
  const SceneRender f = render(s, "jsinc", Mapping::forward);
  const InteriorAgreement a = interior_agreement(f, render(s, "jsinc", Mapping::backward));
  MESSAGE(
      fmt::format("lod_footprint 1: {} samples (default: {}), levels {}, weight within 0.05 of 1 on {:.2f}%",
                  f.stats["samples"].dump(), by_default.stats["samples"].dump(),
                  f.stats["objects"][0]["samples_by_level"].dump(), 100 * a.weight_near_one));
  // Coarser levels share where the default keeps level 0 (and both share the magnified levels
  // of the near rows alike).
  const auto levels = f.stats["objects"][0]["samples_by_level"];
  CHECK(levels.at(0).get<double>() <
        0.8 * by_default.stats["objects"][0]["samples_by_level"].at(0).get<double>());
  CHECK(levels.at(1).get<uint64_t>() > 1000);
  CHECK(a.weight_near_one >= 0.99);
  // Out of range: one located line.
  auto j = nlohmann::json::parse(kPlane);
  j["render"] = {{"lod_footprint", -1}};
  CHECK_THROWS_WITH_AS(parse_scene(j, "plane.json"), doctest::Contains("plane.json:/render/lod_footprint"),
                       InputError);
}
