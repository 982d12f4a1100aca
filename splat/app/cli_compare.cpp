/// `splat compare A B`: the compare job (splat/jobs/compare_job.hpp) on two image files: scores
/// A against the reference B, the band from `--scene`, else an alpha channel, else none.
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
#include "splat/jobs/compare_job.hpp"
#include "splat/studies/study.hpp"

namespace splat {

namespace {

struct CompareOptions {
  std::string a, b, scene, mask = "all", space = "stored", luma = "709", csv, heatmap;
  std::vector<std::string> sets;
  double band = 4, heat_max = 0;
  bool json = false;
};

std::string bins_csv(const Comparison& c) {
  std::string s = "distance_lo,distance_hi,pixels,mse,psnr_db,mean_abs_error\n";
  for (const DistanceBin& b : c.bins)
    s +=
        fmt::format("{},{},{},{:.8g},{},{:.8g}\n", b.lo, b.hi < 0 ? std::string("inf") : std::to_string(b.hi),
                    b.pixels, b.mse, std::isfinite(b.psnr) ? fmt::format("{:.4f}", b.psnr) : "", b.mean_abs);
  return s;
}

int run_compare(const CompareOptions& o) {
  const CompareSpace space = parse_compare_space(o.space, "--space");
  check_compare_mask(o.mask, "--mask");
  const Luma luma = parse_luma(o.luma, "--luma");
  CompareRequest q;
  q.a = read_compare_side(o.a, space, is_float_format(o.b));
  q.b = read_compare_side(o.b, space, is_float_format(o.a));
  if (!o.scene.empty()) q.scene = SceneRequest{.path = o.scene, .sets = o.sets};
  q.band = o.band;
  q.luma = luma;
  const int width = q.b.image.width(), height = q.b.image.height();
  const CompareJob job = run_compare(q);
  const Comparison& c = job.comparison;
  const std::string& source = job.boundary_source;
  if ((o.mask != "all" || !o.csv.empty()) && !c.has_boundary)
    input_error(o.b, "no boundary to measure against ({}); give --scene", source);

  double heat_max = o.heat_max;
  if (!o.heatmap.empty() && heat_max <= 0) {
    // Auto range: the 99.5th percentile of the error, so a few outliers do not wash it out.
    heat_max = std::max(1e-6, quantile(c.error, 0.995));
  }
  if (!o.heatmap.empty()) write_error_map(o.heatmap, c, width, height, heat_max);
  if (!o.csv.empty()) write_file_atomic(o.csv, bins_csv(c));

  nlohmann::json j = job.json;
  j["a"] = o.a;
  j["b"] = o.b;
  j["space"] = o.space;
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
