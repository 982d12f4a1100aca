/// `splat study boundary SCENE -o DIR` (issue "Studies", point 3): the scene backward, forward
/// under each normalization policy (normalize as in the paper; alpha coverage, the remedy; none)
/// and each visibility mode (mesh-depth, fuzzy, none), all with one filter, scored against the
/// supersampled reference over the interior and the boundary band, and by distance to the
/// boundary. The forward error's *excess* over backward is what forward mapping adds; the summary
/// says which share of it lies in the band.

#include <cmath>
#include <fstream>
#include <iostream>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/filters/filter_registry.hpp"
#include "core/image/image_io.hpp"
#include "core/measure/boundary.hpp"
#include "core/measure/distance.hpp"
#include "splat/forward/splatter.hpp"
#include "splat/reference/reference.hpp"
#include "splat/render/aov_images.hpp"
#include "splat/render/render_scene.hpp"
#include "splat/studies/plot.hpp"
#include "splat/studies/study.hpp"
#include "splat/studies/summary_page.hpp"

namespace splat {

namespace fs = std::filesystem;

namespace {

struct Variant {
  std::string name;
  Mapping mapping;
  std::string normalization, visibility, note;
};

const std::vector<Variant>& variants() {
  static const std::vector<Variant> v = {
      {"backward", Mapping::backward, "", "", "per-pixel resampling"},
      {"forward-normalize", Mapping::forward, "normalize", "mesh-depth", "the paper: sum w c / sum w"},
      {"forward-alpha", Mapping::forward, "alpha", "mesh-depth",
       "remedy: weight as coverage, over the background"},
      {"forward-none", Mapping::forward, "none", "mesh-depth", "no division: sum w c"},
      {"forward-clip", Mapping::forward, "normalize", "coverage",
       "remedy: splats clipped to the mesh's coverage"},
      {"forward-fuzzy", Mapping::forward, "normalize", "fuzzy", "visibility by depth tolerance only"},
      {"forward-novis", Mapping::forward, "normalize", "none", "no visibility: every splat lands"},
  };
  return v;
}

// The variants a scene has: a point cloud has no backward mapping (docs/points.md), so its study
// is of the forward variants against the reference alone.
std::vector<Variant> study_variants(const Scene& scene) {
  std::vector<Variant> v = variants();
  for (const ObjectDesc& d : scene.objects)
    if (d.points.given) {
      v.erase(v.begin());
      break;
    }
  return v;
}

size_t index_of(const std::vector<Variant>& vs, const std::string& name) {
  for (size_t k = 0; k < vs.size(); ++k)
    if (vs[k].name == name) return k;
  return 0;
}

double squared_error(const RegionScore& s) {
  return s.mse * 3.0 * static_cast<double>(s.pixels);
}

// The filter both mappings use: the one asked for, which must splat, or the scene's own; a
// scene filter that cannot splat gives way to the paper's sinc, said in `note`.
std::string splattable_filter(const Scene& scene, const StudyOptions& o, std::string& note) {
  const std::string filter = o.filter.empty() ? scene.render.filter : o.filter;
  const auto made = make_filter(filter, o.filter.empty() ? scene.render.filter_where : "--filter");
  if (!o.filter.empty()) require_splattable(*made, filter, "--filter");
  if (is_splattable(*made)) return filter;
  note = fmt::format(" (the scene's `{}` is backward only)", filter);
  return "jsinc";
}

// band.png: the boundary pixels yellow, the rest of the band blue.
void write_band_image(const fs::path& path, const StudyReference& reference, double band_px) {
  const int w = reference.render.color.width(), h = reference.render.color.height();
  Image band(w, h, Rgba{0, 0, 0, 1});
  for (size_t i = 0; i < band.pixel_count(); ++i)
    if (reference.distance[i] <= band_px)
      band.data()[i] = reference.seeds[i] ? Rgba{1, 1, 0, 1} : Rgba{0.2f, 0.4f, 1, 1};
  write_png(path, band);
}

// The scene under one variant's mapping, normalization and visibility, with its pictures.
SceneRender render_variant(const Scene& scene, const Variant& v, const std::string& filter,
                           const StudyOptions& o) {
  Scene s = scene;
  s.render.mapping = v.mapping;
  if (!v.normalization.empty()) s.render.normalization = parse_policy<Normalization>(v.normalization, v.name);
  if (!v.visibility.empty()) s.render.visibility = parse_policy<Visibility>(v.visibility, v.name);
  SceneRender r = render_scene(s, {filter, "--filter", o.threads, o.quiet});
  write_png(o.out_dir / (v.name + ".png"), r.color);
  if (v.mapping == Mapping::forward) {
    write_false_color((o.out_dir / (v.name + ".weight.png")).string(), r, "weight");
    write_false_color((o.out_dir / (v.name + ".leakage.png")).string(), r, "leakage");
  }
  return r;
}

// error_by_distance.csv (one MSE column per variant) and its plot; a note if it was not drawn.
std::string write_error_by_distance(const std::vector<Variant>& vs, const std::vector<Comparison>& scores,
                                    const std::string& scene_path, const StudyOptions& o) {
  std::string csv = "distance_px,pixels";
  for (const Variant& v : vs) csv += "," + v.name;
  csv += "\n";
  for (size_t b = 0; b < scores[0].bins.size(); ++b) {
    csv += fmt::format("{},{}", scores[0].bins[b].lo, scores[0].bins[b].pixels);
    for (const Comparison& c : scores) csv += fmt::format(",{:.8g}", c.bins[b].mse);
    csv += "\n";
  }
  write_file_atomic((o.out_dir / "error_by_distance.csv").string(), csv);
  Plot plot;
  plot.name = "error_by_distance";
  plot.title = fmt::format("{}: error against the reference by distance to the nearest boundary", scene_path);
  plot.xlabel = "distance to the nearest coverage or depth edge (px; last bin: 32 and more)";
  plot.ylabel = "MSE (sRGB values)";
  plot.settings = {
      "set logscale y", "set format y '10^{%L}'",
      fmt::format("set arrow from {0},graph 0 to {0},graph 1 nohead dashtype 2 lc rgb 'gray'", o.band)};
  for (size_t k = 0; k < vs.size(); ++k)
    plot.series.push_back(fmt::format("'error_by_distance.csv' skip 1 using 1:{} with linespoints title '{}'",
                                      k + 3, vs[k].name));
  return write_plot(o.out_dir, plot);
}

// Variant k's row of summary.json, and its line of the summary's table into md: where its error
// lives, its excess over backward (what the mapping adds) and its leaking pixels.
// Without a backward variant (a cloud), no excess.
nlohmann::json variant_row(size_t k, const std::vector<Variant>& vs, const std::vector<Comparison>& scores,
                           const SceneRender& r, const std::vector<float>& distance, double band_px,
                           std::string& md) {
  const Variant& v = vs[k];
  const Comparison& c = scores[k];
  const bool has_backward = vs[0].mapping == Mapping::backward;
  const Comparison& back = scores[0];
  const double share = squared_error(c.all) > 0 ? squared_error(c.boundary) / squared_error(c.all) : 0;
  const double excess_all = has_backward ? squared_error(c.all) - squared_error(back.all) : 0;
  const double excess_band = has_backward ? squared_error(c.boundary) - squared_error(back.boundary) : 0;
  const bool has_excess = has_backward && k > 0 && excess_all > 0;
  uint64_t leak_band = 0, leak_interior = 0;
  if (v.mapping == Mapping::forward)
    for (size_t i = 0; i < r.weight.size(); ++i)
      if (r.landed[i] && std::abs(1 - r.weight[i]) > 0.05)
        (distance[i] <= band_px ? leak_band : leak_interior)++;
  md += fmt::format("| {} | {:.2f} | {:.4f} | {:.2f} | {:.2f} | {:.4f} | {:.0f}% | {} | {} |\n", v.name,
                    c.all.psnr, c.all.ssim, c.interior.psnr, c.boundary.psnr, c.boundary.ssim, 100 * share,
                    has_excess ? fmt::format("{:.0f}%", 100 * excess_band / excess_all) : "-",
                    v.mapping == Mapping::forward ? fmt::format("{} / {}", leak_band, leak_interior) : "-");
  return {
      {"variant", v.name},
      {"mapping", to_string(v.mapping)},
      {"normalization", v.normalization},
      {"visibility", v.visibility},
      {"note", v.note},
      {"scores", c.to_json()},
      {"error_share_in_band", share},
      {"excess_over_backward", has_backward ? nlohmann::json(excess_all / (3.0 * c.all.pixels)) : nullptr},
      {"excess_share_in_band", has_excess ? nlohmann::json(excess_band / excess_all) : nullptr},
      {"leaking_pixels_band", leak_band},
      {"leaking_pixels_interior", leak_interior}};
}

// A shard's renders, kept for the merge in DIR/parts/ as float EXRs: their values, read back,
// are the values a run of one shard scores (an EXR's floats are stored as they are).
fs::path part_path(const StudyOptions& o, const std::string& name) {
  return o.out_dir / "parts" / (name + ".exr");
}

void write_reference_part(const StudyOptions& o, const ReferenceRender& r) {
  write_part_image(part_path(o, "reference"), r.color,
                   {{"Z", r.depth}, {"covered", as_floats(r.covered)}, {"undersampled", r.undersampled}},
                   {{"splat:reference", r.description},
                    {"splat:undersampled_pixels", std::to_string(r.undersampled_pixels)}});
}

ReferenceRender read_reference_part(const StudyOptions& o) {
  const fs::path path = part_path(o, "reference");
  const ExrChannels c = read_study_part(path);
  ReferenceRender r;
  r.color = part_color(c, path);
  r.depth = part_channel(c, "Z", path);
  r.undersampled = part_channel(c, "undersampled", path);
  for (float v : part_channel(c, "covered", path)) r.covered.push_back(static_cast<uint8_t>(v));
  r.description = read_metadata(path.string(), "splat:reference");
  r.undersampled_pixels = std::stoull("0" + read_metadata(path.string(), "splat:undersampled_pixels"));
  return r;
}

void write_variant_part(const StudyOptions& o, const Variant& v, const SceneRender& r) {
  std::vector<NamedChannel> extra;
  if (v.mapping == Mapping::forward) extra = {{"weight", r.weight}, {"landed", as_floats(r.landed)}};
  write_part_image(part_path(o, v.name), r.color, std::move(extra));
}

SceneRender read_variant_part(const StudyOptions& o, const Variant& v) {
  const fs::path path = part_path(o, v.name);
  const ExrChannels c = read_study_part(path);
  SceneRender r;
  r.color = part_color(c, path);
  if (v.mapping == Mapping::forward) {
    r.weight = part_channel(c, "weight", path);
    for (float x : part_channel(c, "landed", path)) r.landed.push_back(static_cast<uint8_t>(x));
  }
  return r;
}

// The reference's own pictures: the reference and the band.
void write_reference_pictures(const StudyOptions& o, const StudyReference& reference) {
  write_png(o.out_dir / "reference.png", reference.render.color);
  write_band_image(o.out_dir / "band.png", reference, o.band);
}

}  // namespace

nlohmann::json study_boundary(const std::string& scene_path, const StudyOptions& o) {
  Scene scene = load_scene(scene_path, o.sets);
  std::string filter_note;
  const std::string filter = splattable_filter(scene, o, filter_note);
  fs::create_directories(o.out_dir);
  const std::vector<Variant> vs = study_variants(scene);

  // A shard of several: its renders (part 0 the reference, part k variant k - 1) into parts/.
  if (o.shards > 1 && !o.merge) {
    fs::create_directories(o.out_dir / "parts");
    nlohmann::json parts = nlohmann::json::array();
    for (size_t k = static_cast<size_t>(o.shard); k <= vs.size(); k += static_cast<size_t>(o.shards)) {
      if (k == 0) {
        const StudyReference reference = study_reference(scene, o.spp, o.pixel, o.threads, o.quiet);
        write_reference_pictures(o, reference);
        write_reference_part(o, reference.render);
        parts.push_back("reference");
      } else {
        write_variant_part(o, vs[k - 1], render_variant(scene, vs[k - 1], filter, o));
        parts.push_back(vs[k - 1].name);
      }
    }
    return {{"parts", parts}};
  }

  // One shard renders every part here; the merge reads the shards' parts back.
  const StudyReference reference = o.merge ? scored_reference(read_reference_part(o))
                                           : study_reference(scene, o.spp, o.pixel, o.threads, o.quiet);
  if (!o.merge) write_reference_pictures(o, reference);
  const ReferenceRender& ref = reference.render;
  const int w = ref.color.width(), h = ref.color.height();
  const std::vector<float>& distance = reference.distance;
  const Image& ref_display = reference.display;

  nlohmann::json rows = nlohmann::json::array();
  std::vector<Comparison> scores;
  std::vector<SceneRender> renders;
  const bool has_backward = vs[0].mapping == Mapping::backward;
  for (const Variant& v : vs) {
    SceneRender r = o.merge ? read_variant_part(o, v) : render_variant(scene, v, filter, o);
    scores.push_back(compare_images(display_values(r.color), ref_display, distance, o.band, Luma::rec709));
    renders.push_back(std::move(r));
  }
  // One error scale for every map: the 99.5th percentile of the paper's forward error.
  const size_t paper_k = index_of(vs, "forward-normalize");
  const double heat_max = std::max(1e-3, quantile(scores[paper_k].error, 0.995));
  for (size_t k = 0; k < vs.size(); ++k)
    write_error_map(o.out_dir / (vs[k].name + ".error.png"), scores[k], w, h, heat_max);

  std::vector<std::string> notes;
  if (std::string note = write_error_by_distance(vs, scores, scene_path, o); !note.empty())
    notes.push_back(note);

  // Summary: where the error lives.
  const Comparison& back = scores[0];
  std::string md = fmt::format(
      "# Boundary study: {}\n\nFilter `{}`{}; reference {}; band: within {} px of a coverage or depth edge "
      "({} of {} pixels). Scores on sRGB values against the reference; PSNR in dB.\n\n"
      "| variant | all PSNR | all SSIM | interior PSNR | band PSNR | band SSIM | error in band | excess in "
      "band | "
      "leaking px (band / interior) |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|\n",
      scene_path, filter, filter_note, ref.description, o.band, back.boundary.pixels, back.all.pixels);
  for (size_t k = 0; k < vs.size(); ++k)
    rows.push_back(variant_row(k, vs, scores, renders[k], distance, o.band, md));
  const nlohmann::json& paper = rows[paper_k];
  const nlohmann::json& remedy = rows[index_of(vs, "forward-alpha")];
  const nlohmann::json& clip = rows[index_of(vs, "forward-clip")];
  md += fmt::format(
      "\n*Error in band*: share of the squared error inside the band. *Excess in band*: of the squared error "
      "a "
      "variant has beyond backward mapping's, the share inside the band. *Leaking px*: forward pixels whose "
      "weight sum is off by more than 0.05.\n\n"
      "{}"
      "In the band, the remedies score {:.2f} dB (`alpha`: weight as coverage) and {:.2f} dB (`clip`: splats "
      "clipped to the coverage) against {:.2f} dB for `normalize`{}.\n",
      has_backward
          ? fmt::format(
                "Forward mapping as in the paper (`normalize`) adds {:.3g} MSE over backward; {} of that "
                "excess lies within {} px of a boundary. ",
                paper["excess_over_backward"].get<double>(),
                paper["excess_share_in_band"].is_null()
                    ? std::string("none")
                    : fmt::format("{:.0f}%", 100 * paper["excess_share_in_band"].get<double>()),
                o.band)
          : std::string(
                "The scene holds a point cloud, which has no backward mapping: its forward variants are "
                "scored against the reference alone. "),
      remedy["scores"]["boundary"]["psnr_db"].get<double>(),
      clip["scores"]["boundary"]["psnr_db"].get<double>(),
      paper["scores"]["boundary"]["psnr_db"].get<double>(),
      has_backward ? fmt::format(" and {:.2f} dB backward", back.boundary.psnr) : std::string());
  md +=
      "\nFiles: `reference.png`, `band.png` (yellow: boundary pixels, blue: band), `<variant>.png`, "
      "`<variant>.error.png` (one scale, 0 to " +
      fmt::format("{:.3g}", heat_max) +
      "), forward `<variant>.weight.png` and `.leakage.png`, `error_by_distance.csv` and `.png` (`.gp` to "
      "restyle), `summary.json`.\n";
  nlohmann::json summary = {{"scene", scene_path},
                            {"filter", filter},
                            {"reference", ref.description},
                            {"reference_undersampled_pixels", ref.undersampled_pixels},
                            {"band_px", o.band},
                            {"band_pixels", back.boundary.pixels},
                            {"heat_max", heat_max},
                            {"variants", rows}};
  write_file_atomic((o.out_dir / "summary.json").string(),
                    summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  // Last, so that the page lists every file the study wrote.
  write_summary_page(o.out_dir, "splat study boundary: " + scene_path, md, notes);
  if (!o.quiet) std::cout << md;
  return summary;
}

}  // namespace splat
