#include "splat/jobs/compare_job.hpp"

#include <cmath>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "core/image/image_io.hpp"
#include "splat/scene/scene_boundary.hpp"
#include "splat/studies/study.hpp"

namespace splat {

CompareJob run_compare(const CompareRequest& q) {
  const Image &a = q.a.image, &b = q.b.image;
  if (a.width() != b.width() || a.height() != b.height())
    input_error(q.a.name, "is {}x{} but {} is {}x{}", a.width(), a.height(), q.b.name, b.width(), b.height());
  CompareJob job;
  std::vector<float> distance;
  if (q.scene) {
    const SceneSource s = read_scene(*q.scene, q.caller);
    job.boundary_source = "scene coverage and depth edges of " + s.given;
    distance = scene_boundary_distance(s.document.scene, b.width(), b.height(), s.given);
  } else {
    const CompareSide* with_alpha = q.b.channels % 2 == 0 ? &q.b : q.a.channels % 2 == 0 ? &q.a : nullptr;
    if (with_alpha) {
      job.boundary_source = fmt::format("coverage edges of the alpha channel of {}", with_alpha->name);
      distance = alpha_boundary_distance(with_alpha->image);
    } else {
      job.boundary_source = fmt::format("none (no {}, no alpha channel)", option_name(q.caller, "scene"));
    }
  }
  job.comparison = compare_images(a, b, distance, q.band, q.luma);
  job.json = job.comparison.to_json();
  job.json["luma"] = q.luma == Luma::rec709 ? "rec709" : "rec601";
  job.json["boundary_source"] = job.boundary_source;
  // The error by distance to the boundary, 1 px bins (the rows of compare --csv).
  nlohmann::json bins = nlohmann::json::array();
  for (const DistanceBin& d : job.comparison.bins)
    bins.push_back({{"distance_lo", d.lo},
                    {"distance_hi", d.hi < 0 ? nlohmann::json() : nlohmann::json(d.hi)},
                    {"pixels", d.pixels},
                    {"mse", d.mse},
                    {"psnr_db", std::isfinite(d.psnr) ? nlohmann::json(d.psnr) : nlohmann::json()},
                    {"mean_abs_error", d.mean_abs}});
  job.json["bins"] = bins;
  return job;
}

CompareSpace parse_compare_space(const std::string& name, const std::string& where) {
  if (name == "stored") return CompareSpace::stored;
  if (name == "srgb") return CompareSpace::srgb;
  if (name == "linear") return CompareSpace::linear;
  usage_error(where, "unknown space '{}' (valid: stored, srgb, linear)", name);
}

void check_compare_mask(const std::string& mask, const std::string& where) {
  if (mask != "all" && mask != "interior" && mask != "boundary")
    usage_error(where, "unknown mask '{}' (valid: all, interior, boundary)", mask);
}

CompareSide read_compare_side(const std::string& path, CompareSpace space, bool other_float) {
  const bool is_float = is_float_format(path);
  const bool decode = space == CompareSpace::linear && !is_float;
  LoadedImage loaded = read_image(path, decode ? ColorSpace::srgb : ColorSpace::linear);
  const bool encode =
      is_float && (space == CompareSpace::srgb || (space == CompareSpace::stored && !other_float));
  if (encode) loaded.image = display_values(loaded.image);
  return {std::move(loaded.image), loaded.channels, path};
}

}  // namespace splat
