/// `splat study zoom SCENE -o DIR` (docs/gaussians.md): a Gaussian scene rendered at 1/8, 1/4,
/// 1/2, 1, 2 and 4 times its camera's resolution (the field of view kept: Mip-Splatting's
/// protocol, zooming out below 1 and in above), by every screen-space filter, each scored against
/// the reference at that scale (the same Gaussians unfiltered, n x n samples a pixel, n / scale
/// when zoomed out, so it samples as finely as at the camera's resolution): PSNR and
/// SSIM on the display values the renders hold. Writes zoom.csv, summary.md / index.html with
/// the table and each scale's winner, zoom_psnr.png (gnuplot) and montage.png (the 1/8 renders
/// and their reference, magnified to the camera's size, nearest).

#include <cmath>
#include <iostream>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/image/color.hpp"
#include "core/image/image_io.hpp"
#include "splat/gaussians/gaussian_filter.hpp"
#include "splat/reference/reference.hpp"
#include "splat/render/render_scene.hpp"
#include "splat/studies/montage.hpp"
#include "splat/studies/plot.hpp"
#include "splat/studies/study.hpp"
#include "splat/studies/summary_page.hpp"

namespace splat {

namespace fs = std::filesystem;

namespace {

// Display values to the linear values montages and write_png encode (so the PNG shows them).
Image display_to_linear(const Image& display) {
  Image out = display;
  for (size_t i = 0; i < out.pixel_count(); ++i) {
    Rgba& c = out.data()[i];
    c = {srgb_to_linear(c.r), srgb_to_linear(c.g), srgb_to_linear(c.b), c.a};
  }
  return out;
}

// `image` magnified `factor` times, nearest.
Image magnified(const Image& image, int factor) {
  Image out(image.width() * factor, image.height() * factor);
  for (int y = 0; y < out.height(); ++y)
    for (int x = 0; x < out.width(); ++x) out.at(x, y) = image.at(x / factor, y / factor);
  return out;
}

std::string scale_name(double s) {
  return s < 1 ? fmt::format("1/{}", static_cast<int>(std::lround(1 / s))) : fmt::format("{}", s);
}

// The scene at `scale` times the camera's resolution, its field of view kept.
Scene scaled_scene(const Scene& base, double s) {
  Scene scene = base;
  scene.camera.width = std::max(1, static_cast<int>(std::lround(base.camera.width * s)));
  scene.camera.height = std::max(1, static_cast<int>(std::lround(base.camera.height * s)));
  return scene;
}

// One scale's images: the reference, then each filter's render.
struct ScaleImages {
  Image reference;
  std::vector<Image> filtered;
};

fs::path part_path(const ZoomStudyOptions& o, double s, const std::string& name) {
  return o.out_dir / "parts" / fmt::format("{}-x{}.exr", name, s);
}

// Renders scale s: the reference and each filter, with their PNGs in renders/; a shard keeps
// them in parts/ for the merge.
ScaleImages render_scale(const Scene& base, double s, const std::vector<std::string>& filters,
                         const ZoomStudyOptions& o, bool keep_parts) {
  const Scene scene = scaled_scene(base, s);
  // The reference resolves the Gaussians at the camera's own sampling whatever the scale: n /
  // scale samples a pixel when zoomed out (a pixel at 1/8 covers 8 x 8 of the camera's).
  ReferenceOptions ro;
  ro.spp = std::min(64, static_cast<int>(std::lround(o.spp / std::min(1.0, s))));
  ro.threads = o.threads, ro.quiet = true;
  ScaleImages out;
  out.reference = render_reference(scene, ro).color;
  write_png(o.out_dir / "renders" / fmt::format("reference-x{}.png", s), display_to_linear(out.reference));
  if (keep_parts) write_part_image(part_path(o, s, "reference"), out.reference);
  for (size_t f = 0; f < filters.size(); ++f) {
    SceneRenderOptions so;
    so.gaussian_filter_spec = filters[f];
    so.filter_where = "--filters";
    so.threads = o.threads;
    so.quiet = true;
    out.filtered.push_back(render_scene(scene, so).color);
    write_png(
        o.out_dir / "renders" / fmt::format("{}-x{}.png", filters[f].substr(0, filters[f].find(':')), s),
        display_to_linear(out.filtered.back()));
    if (keep_parts) write_part_image(part_path(o, s, std::to_string(f)), out.filtered.back());
  }
  return out;
}

// Scale s's images as a shard rendered them.
ScaleImages read_scale(double s, const std::vector<std::string>& filters, const ZoomStudyOptions& o) {
  ScaleImages out;
  const fs::path ref = part_path(o, s, "reference");
  out.reference = part_color(read_study_part(ref), ref);
  for (size_t f = 0; f < filters.size(); ++f) {
    const fs::path p = part_path(o, s, std::to_string(f));
    out.filtered.push_back(part_color(read_study_part(p), p));
  }
  return out;
}

}  // namespace

nlohmann::json study_zoom(const std::string& scene_path, const ZoomStudyOptions& o) {
  Stopwatch total;
  const Scene base = load_scene(scene_path, o.sets);
  if (!base.has_gaussians())
    input_error(scene_path, "the zoom study is of Gaussian splat scenes: its objects are not Gaussians");
  // Every filter is scored against the reference of the model it renders (render.gaussian_model:
  // `--set render.gaussian_model=ray` studies the ray model); analytic is the affine model's.
  const bool rays = base.render.gaussian_model == GaussianModel::ray;
  std::vector<std::string> filters = o.filters;
  if (filters.empty())
    for (const auto& e : gaussian_filter_registry().entries())
      if (e.name != "none" && !(rays && e.name == "analytic")) filters.push_back(e.name);
  for (const std::string& f : filters) (void)parse_gaussian_filter(f, "--filters");
  fs::create_directories(o.out_dir / "renders");

  // A shard of several: its scales' images into parts/ (the scales numbered in their order).
  if (o.shards > 1 && !o.merge) {
    fs::create_directories(o.out_dir / "parts");
    nlohmann::json parts = nlohmann::json::array();
    for (size_t k = static_cast<size_t>(o.shard); k < o.scales.size(); k += static_cast<size_t>(o.shards)) {
      render_scale(base, o.scales[k], filters, o, true);
      parts.push_back(o.scales[k]);
    }
    return {{"parts", parts}};
  }

  std::string csv = "scale,width,height,filter,psnr_db,ssim\n";
  nlohmann::json rows = nlohmann::json::array(), winners = nlohmann::json::object();
  std::vector<Panel> panels;
  std::string md = fmt::format(
      "# Zoom study: {}\n\nThe {} model (render.gaussian_model). Each filter's render against the reference "
      "at its scale (the same Gaussians "
      "without a filter, {} x {} samples a pixel, divided by the scale below 1), PSNR (dB) / SSIM on the "
      "display values. Scales below 1 "
      "zoom out (the camera's resolution times the scale, the field of view kept), above 1 zoom in.\n\n",
      scene_path, to_string(base.render.gaussian_model), o.spp, o.spp);
  std::string header = "| filter |", rule = "|---|";
  for (double s : o.scales) header += fmt::format(" {} |", scale_name(s)), rule += "---|";
  std::vector<std::string> table_rows(filters.size());
  for (size_t f = 0; f < filters.size(); ++f) table_rows[f] = fmt::format("| `{}` |", filters[f]);
  std::string winner_row = "| **best PSNR** |";
  for (double s : o.scales) {
    const Scene scene = scaled_scene(base, s);
    const ScaleImages images = o.merge ? read_scale(s, filters, o) : render_scale(base, s, filters, o, false);
    const Image& ref = images.reference;
    const std::string tag = scale_name(s);
    const bool smallest = s == o.scales.front();
    const int factor = std::max(1, static_cast<int>(std::lround(1 / s)));
    if (smallest) panels.push_back({magnified(display_to_linear(ref), factor), "reference", tag});
    double best = -1;
    std::string best_filter;
    for (size_t f = 0; f < filters.size(); ++f) {
      const Image& r = images.filtered[f];
      const Comparison c = compare_images(r, ref, {}, 0, Luma::rec709);
      const double psnr = c.all.psnr, ssim = c.all.ssim;
      csv += fmt::format("{},{},{},{},{:.4f},{:.5f}\n", s, scene.camera.width, scene.camera.height,
                         filters[f], psnr, ssim);
      rows.push_back({{"scale", s}, {"filter", filters[f]}, {"psnr_db", psnr}, {"ssim", ssim}});
      table_rows[f] += fmt::format(" {:.2f} / {:.4f} |", psnr, ssim);
      if (psnr > best) best = psnr, best_filter = filters[f];
      if (smallest)
        panels.push_back(
            {magnified(display_to_linear(r), factor), filters[f], fmt::format("{}: {:.2f} dB", tag, psnr)});
    }
    winners[tag] = best_filter;
    winner_row += fmt::format(" `{}` |", best_filter);
  }
  md += header + "\n" + rule + "\n";
  for (const std::string& row : table_rows) md += row + "\n";
  md += winner_row +
        "\n\n![PSNR by scale](zoom_psnr.png)\n\n![The smallest scale's renders, magnified](montage.png)\n";
  write_file_atomic((o.out_dir / "zoom.csv").string(), csv);

  Plot plot;
  plot.name = "zoom_psnr";
  plot.title = "PSNR against the reference by scale";
  plot.xlabel = "scale (times the camera's resolution)";
  plot.ylabel = "PSNR (dB)";
  plot.settings = {"set logscale x 2", "set datafile separator ','", "set key outside right", "set grid"};
  for (const std::string& f : filters)
    plot.series.push_back(
        fmt::format("'zoom.csv' skip 1 using 1:(strcol(4) eq {} ? $5 : 1/0) with points title {}",
                    gnuplot_quote(f), gnuplot_quote(f)));
  std::vector<std::string> notes;
  if (std::string note = write_plot(o.out_dir, plot); !note.empty()) notes.push_back(note);
  write_png(o.out_dir / "montage.png", make_montage(panels, 4));
  // No time in the file: a merge of shards writes what a run of one shard writes, byte for byte.
  nlohmann::json summary = {{"scene", scene_path}, {"gaussian_model", to_string(base.render.gaussian_model)},
                            {"spp", o.spp},        {"filters", filters},
                            {"rows", rows},        {"winners", winners}};
  write_file_atomic((o.out_dir / "summary.json").string(), summary.dump(2) + "\n");
  write_summary_page(o.out_dir, "splat study zoom", md, notes);
  if (!o.quiet) std::cout << md;
  summary["seconds"] = total.seconds();
  return summary;
}

}  // namespace splat
