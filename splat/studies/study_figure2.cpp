/// `splat study figure2 -o DIR` (issue "Studies", point 6): the paper's Fig. 2 on bunny-text.
/// MIP-map (trilinear), EWA and the Jacobian sinc, backward and forward (trilinear has no
/// forward form: it is a lookup, not a kernel one can splat), and the sinc forward under the two
/// remedies of the boundary study (alpha coverage; splats clipped to coverage), and the radial `jinc`
/// both ways (docs/filters.md), beside the supersampled
/// reference; each panel labeled with its PSNR / SSIM against the reference, all and in the
/// boundary band, and a zoomed inset of the same region: the window of the reference with the
/// most detail (largest luminance gradient energy) on the surface.

#include <cmath>
#include <iostream>

#include <fmt/format.h>

#include "core/base/files.hpp"
#include "core/measure/boundary.hpp"
#include "core/measure/distance.hpp"
#include "splat/reference/reference.hpp"
#include "splat/render/render_scene.hpp"
#include "splat/studies/montage.hpp"
#include "splat/studies/study.hpp"
#include "splat/studies/summary_page.hpp"

namespace splat {

namespace fs = std::filesystem;

namespace {

// The square window (side `size`, on a grid of size / 4) with the most gradient energy among
// those wholly covered.
Tile detail_window(const Image& ref, const std::vector<uint8_t>& covered, int size) {
  const int w = ref.width(), h = ref.height();
  Tile best{0, 0, std::min(size, w), std::min(size, h)};
  double best_energy = -1;
  const int step = std::max(1, size / 4);
  for (int y0 = 0; y0 + size <= h; y0 += step)
    for (int x0 = 0; x0 + size <= w; x0 += step) {
      double e = 0;
      bool full = true;
      for (int y = y0; y < y0 + size && full; ++y)
        for (int x = x0; x < x0 + size; ++x) {
          if (!covered[static_cast<size_t>(y) * w + x]) {
            full = false;
            break;
          }
          if (x + 1 < w && y + 1 < h) {
            const double gx = luminance(ref.at(x + 1, y)) - luminance(ref.at(x, y));
            const double gy = luminance(ref.at(x, y + 1)) - luminance(ref.at(x, y));
            e += gx * gx + gy * gy;
          }
        }
      if (full && e > best_energy) best_energy = e, best = Tile{x0, y0, x0 + size, y0 + size};
    }
  return best;
}

}  // namespace

nlohmann::json study_figure2(const Figure2Options& o) {
  const Scene scene = load_scene(o.scene, o.sets);
  fs::create_directories(o.out_dir);
  const StudyReference reference = study_reference(scene, o.spp, o.pixel, o.threads, o.quiet);
  const ReferenceRender& ref = reference.render;
  const int w = ref.color.width();
  const std::vector<float>& distance = reference.distance;
  const Image& ref_display = reference.display;
  const Tile inset = detail_window(ref.color, ref.covered, std::max(16, w / 10));
  const int zoom = std::max(2, (w / 3) / std::max(1, inset.width()));

  struct Entry {
    std::string title, filter, mapping;
  };
  const std::vector<Entry> entries = {{"MIP-map (trilinear), backward", "trilinear", "backward"},
                                      {"EWA, backward", "ewa", "backward"},
                                      {"Jacobian sinc, backward", "jsinc:radius=3", "backward"},
                                      {"EWA, forward", "ewa", "forward"},
                                      {"Jacobian sinc, forward", "jsinc:radius=3", "forward"},
                                      {"Jacobian sinc, forward, alpha", "jsinc:radius=3", "forward-alpha"},
                                      {"Jacobian sinc, forward, clipped", "jsinc:radius=3", "forward-clip"},
                                      {"Radial jinc, backward", "jinc", "backward"},
                                      {"Radial jinc, forward", "jinc", "forward"}};
  std::vector<Panel> panels;
  Image ref_panel = ref.color;
  add_inset(ref_panel, inset, zoom);
  panels.push_back({ref_panel, "reference", ref.description});
  std::string md = fmt::format(
      "# Fig. 2 on {}\n\nAgainst the reference ({}), on sRGB values; band: within {} px of a coverage or "
      "depth "
      "edge.\n\n| panel | filter | PSNR all (dB) | SSIM all | PSNR interior | PSNR band | SSIM band |\n"
      "|---|---|---:|---:|---:|---:|---:|\n",
      o.scene, ref.description, o.band);
  nlohmann::json rows = nlohmann::json::array();
  for (const Entry& e : entries) {
    Scene s = scene;
    // forward-alpha and forward-clip: the remedies of the boundary study (alpha coverage;
    // splats clipped to the mesh's coverage).
    s.render.mapping = parse_mapping(e.mapping.substr(0, e.mapping.find('-')), "");
    if (e.mapping == "forward-alpha") s.render.normalization = Normalization::alpha;
    if (e.mapping == "forward-clip") s.render.visibility = Visibility::coverage;
    const SceneRender r = render_scene(s, {e.filter, "figure2", o.threads, o.quiet});
    const Comparison c = compare_images(display_values(r.color), ref_display, distance, o.band, Luma::rec709);
    const std::string stem = fmt::format("{}-{}", e.filter.substr(0, e.filter.find(':')), e.mapping);
    write_png(o.out_dir / (stem + ".png"), r.color);
    Image panel = r.color;
    add_inset(panel, inset, zoom);
    panels.push_back(
        {panel, e.title, fmt::format("{} all; {} band", score_text(c.all), score_text(c.boundary))});
    md += fmt::format("| {} | `{}` | {:.2f} | {:.4f} | {:.2f} | {:.2f} | {:.4f} |\n", e.title, e.filter,
                      c.all.psnr, c.all.ssim, c.interior.psnr, c.boundary.psnr, c.boundary.ssim);
    rows.push_back({{"panel", e.title},
                    {"filter", e.filter},
                    {"mapping", e.mapping},
                    {"scores", c.to_json()},
                    {"image", stem + ".png"}});
  }
  write_png(o.out_dir / "reference.png", ref.color);
  write_png(o.out_dir / "figure2.png", make_montage(panels, 4));
  md += fmt::format(
      "\nInset: pixels [{}, {}) x [{}, {}) magnified {}x (yellow frame). Montage: `figure2.png`.\n", inset.x0,
      inset.x1, inset.y0, inset.y1, zoom);
  nlohmann::json summary = {{"scene", o.scene},
                            {"reference", ref.description},
                            {"inset", {inset.x0, inset.y0, inset.x1, inset.y1}},
                            {"panels", rows}};
  write_file_atomic((o.out_dir / "summary.json").string(),
                    summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  // Last, so that the page lists every file the study wrote.
  write_summary_page(o.out_dir, "splat study figure2", md, {});
  if (!o.quiet) std::cout << md;
  return summary;
}

}  // namespace splat
