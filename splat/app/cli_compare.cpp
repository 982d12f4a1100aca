/// `splat compare A B`: scores image A against the reference B (comparison.hpp). The boundary
/// band comes from the scene (`--scene`: its coverage and depth edges, boundary.hpp), else from
/// the alpha channel of B (or A) where one has it (coverage edges only), else there is none.
///
/// Values compared (`--space`): `stored` (default) compares what the files hold, so PNG against
/// PNG is on 8-bit codes / 255, as most tools read them, and EXR against EXR is linear; when
/// one file is float and the other is not, the float one is sRGB-encoded first. `srgb` encodes
/// every float file; `linear` decodes every 8-bit file.

#include <algorithm>
#include <cmath>
#include <iostream>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/image/image_io.hpp"
#include "core/measure/comparison.hpp"
#include "splat/app/commands.hpp"
#include "splat/scene/scene.hpp"
#include "splat/scene/scene_boundary.hpp"
#include "splat/studies/study.hpp"

namespace splat {

namespace {

struct CompareOptions {
  std::string a, b, scene, mask = "all", space = "stored", luma = "709", csv, heatmap;
  std::vector<std::string> sets;
  double band = 4, heat_max = 0;
  bool json = false;
};

struct Side {
  LoadedImage loaded;
  bool is_float = false;
};

Side load_side(const std::string& path, const std::string& space, bool other_float) {
  Side s;
  s.is_float = is_float_format(path);
  const bool decode = space == "linear" && !s.is_float;
  s.loaded = read_image(path, decode ? ColorSpace::srgb : ColorSpace::linear);
  const bool encode = s.is_float && (space == "srgb" || (space == "stored" && !other_float));
  if (encode) s.loaded.image = display_values(s.loaded.image);
  return s;
}

// Distance to the nearest boundary pixel, from the scene or from an alpha channel.
std::vector<float> boundary_distance(const CompareOptions& o, const Side& a, const Side& b,
                                     std::string* source) {
  if (!o.scene.empty()) {
    *source = "scene coverage and depth edges of " + o.scene;
    return scene_boundary_distance(load_scene(o.scene, o.sets), b.loaded.image.width(),
                                   b.loaded.image.height(), o.scene);
  }
  const Side* with_alpha = b.loaded.channels % 2 == 0 ? &b : a.loaded.channels % 2 == 0 ? &a : nullptr;
  if (!with_alpha) {
    *source = "none (no --scene, no alpha channel)";
    return {};
  }
  *source = fmt::format("coverage edges of the alpha channel of {}", with_alpha == &b ? o.b : o.a);
  return alpha_boundary_distance(with_alpha->loaded.image);
}

std::string bins_csv(const Comparison& c) {
  std::string s = "distance_lo,distance_hi,pixels,mse,psnr_db,mean_abs_error\n";
  for (const DistanceBin& b : c.bins)
    s +=
        fmt::format("{},{},{},{:.8g},{},{:.8g}\n", b.lo, b.hi < 0 ? std::string("inf") : std::to_string(b.hi),
                    b.pixels, b.mse, std::isfinite(b.psnr) ? fmt::format("{:.4f}", b.psnr) : "", b.mean_abs);
  return s;
}

int run_compare(const CompareOptions& o) {
  if (o.space != "stored" && o.space != "srgb" && o.space != "linear")
    usage_error("--space", "unknown space '{}' (valid: stored, srgb, linear)", o.space);
  if (o.mask != "all" && o.mask != "interior" && o.mask != "boundary")
    usage_error("--mask", "unknown mask '{}' (valid: all, interior, boundary)", o.mask);
  const Luma luma = parse_luma(o.luma, "--luma");
  const Side a = load_side(o.a, o.space, is_float_format(o.b));
  const Side b = load_side(o.b, o.space, is_float_format(o.a));
  if (a.loaded.image.width() != b.loaded.image.width() || a.loaded.image.height() != b.loaded.image.height())
    input_error(o.a, "is {}x{} but {} is {}x{}", a.loaded.image.width(), a.loaded.image.height(), o.b,
                b.loaded.image.width(), b.loaded.image.height());
  std::string source;
  const std::vector<float> distance = boundary_distance(o, a, b, &source);
  const Comparison c = compare_images(a.loaded.image, b.loaded.image, distance, o.band, luma);
  if ((o.mask != "all" || !o.csv.empty()) && !c.has_boundary)
    input_error(o.b, "no boundary to measure against ({}); give --scene", source);

  double heat_max = o.heat_max;
  if (!o.heatmap.empty() && heat_max <= 0) {
    // Auto range: the 99.5th percentile of the error, so a few outliers do not wash it out.
    heat_max = std::max(1e-6, quantile(c.error, 0.995));
  }
  if (!o.heatmap.empty())
    write_error_map(o.heatmap, c, a.loaded.image.width(), a.loaded.image.height(), heat_max);
  if (!o.csv.empty()) write_file_atomic(o.csv, bins_csv(c));

  nlohmann::json j = c.to_json();
  j["a"] = o.a;
  j["b"] = o.b;
  j["space"] = o.space;
  j["luma"] = luma == Luma::rec709 ? "rec709" : "rec601";
  j["boundary_source"] = source;
  if (!o.heatmap.empty()) j["heatmap"] = {{"file", o.heatmap}, {"max", heat_max}};
  if (o.json) {
    std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else if (o.mask != "all") {
    const RegionScore& s = o.mask == "interior" ? c.interior : c.boundary;
    std::cout << fmt::format("{}: MSE {:.6e}  PSNR {:.3f} dB  SSIM {:.5f}  ({} px)\n", o.mask, s.mse, s.psnr,
                             s.ssim, s.pixels);
  } else {
    std::cout << fmt::format("{} vs {} ({} values, SSIM on {} luma; band {} px from {})\n", o.a, o.b, o.space,
                             luma == Luma::rec709 ? "Rec. 709" : "Rec. 601", o.band, source)
              << c.to_string();
  }
  return 0;
}

}  // namespace

Command add_compare_command(CLI::App& app) {
  auto o = std::make_shared<CompareOptions>();
  CLI::App* sub =
      app.add_subcommand("compare", "score image A against reference B: MSE, PSNR, SSIM by region");
  sub->add_option("a", o->a, "image to score")->required();
  sub->add_option("b", o->b, "reference image")->required();
  sub->add_option("--scene", o->scene, "scene file whose coverage and depth edges define the boundary band");
  sub->add_option("--set", o->sets, "PATH=VALUE: override one value of --scene");
  sub->add_option("--band", o->band, "boundary band width d in pixels")->check(CLI::Range(0.0, 1e6));
  sub->add_option("--mask", o->mask, "print one region: all, interior (farther than d), boundary (within d)");
  sub->add_option("--space", o->space, "values compared: stored (default), srgb, linear");
  sub->add_option("--luma", o->luma, "SSIM luminance weights: 709 (default) or 601");
  sub->add_option("--csv", o->csv, "write the error binned by distance to the boundary (1 px bins)");
  sub->add_option("--heatmap", o->heatmap, "write the per-pixel error as a heat-map PNG");
  sub->add_option("--heat-max", o->heat_max, "error at the top of the heat-map (default: 99.5th percentile)");
  sub->add_flag("--json", o->json, "print every region as JSON");
  return [o] { return run_compare(*o); };
}

const CommandRegistration registered_compare{50, add_compare_command};

}  // namespace splat
