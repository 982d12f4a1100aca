/// `splat study sweep` (issue "Studies", point 5): scenes x filter SPECs x mappings, each cell
/// rendered and scored against its scene's supersampled reference. A SPEC may hold one brace
/// list, expanded into one SPEC per entry: `jsinc:radius={2,3,4}`. Cells are numbered in a fixed
/// order; `--shard i/n` runs the cells whose number is i modulo n and writes its rows to
/// DIR/parts/shard-i-of-n.csv, so a grid runs as a Slurm job array or under GNU parallel. With one
/// shard (the default), or with `--merge` once all shards are done, the rows are gathered into
/// DIR/sweep.csv and sweep.md, and the cells' images into a labeled montage.

#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/filters/filter_registry.hpp"
#include "core/image/image_io.hpp"
#include "core/measure/boundary.hpp"
#include "core/measure/distance.hpp"
#include "splat/forward/splatter.hpp"
#include "splat/reference/reference.hpp"
#include "splat/render/render_scene.hpp"
#include "splat/studies/montage.hpp"
#include "splat/studies/study.hpp"
#include "splat/studies/summary_page.hpp"

namespace splat {

namespace fs = std::filesystem;

namespace {

std::vector<std::string> expand_braces(const std::string& spec) {
  const size_t open = spec.find('{');
  if (open == std::string::npos) return {spec};
  const size_t close = spec.find('}', open);
  if (close == std::string::npos) usage_error("--filters", "'{}' opens a brace list it does not close", spec);
  std::vector<std::string> out;
  std::stringstream ss(spec.substr(open + 1, close - open - 1));
  for (std::string item; std::getline(ss, item, ',');)
    for (const std::string& rest : expand_braces(spec.substr(close + 1)))
      out.push_back(spec.substr(0, open) + item + rest);
  return out;
}

struct Cell {
  size_t index;
  std::string scene, filter;
  Mapping mapping;
};

std::string slug(const std::string& text) {
  std::string s;
  for (char c : text) s += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' ? c : '_';
  return s;
}

std::string cell_image(const Cell& c) {
  return fmt::format("cells/{}-{}-{}.png", slug(fs::path(c.scene).stem().string()), slug(c.filter),
                     to_string(c.mapping));
}

const char* kHeader =
    "cell,scene,filter,mapping,psnr_all,ssim_all,psnr_interior,ssim_interior,psnr_band,ssim_band,mse_all,"
    "band_pixels,seconds,image\n";

std::vector<std::vector<std::string>> read_rows(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::string field;
    bool quoted = false;
    for (char c : line) {
      if (c == '"')
        quoted = !quoted;
      else if (c == ',' && !quoted)
        fields.push_back(field), field.clear();
      else
        field += c;
    }
    fields.push_back(field);
    if (fields.size() == 14) rows.push_back(fields);
  }
  return rows;
}

nlohmann::json merge(const SweepOptions& o, const std::vector<Cell>& cells) {
  std::map<size_t, std::vector<std::string>> rows;
  const fs::path parts = o.out_dir / "parts";
  for (const auto& entry : fs::exists(parts) ? fs::directory_iterator(parts) : fs::directory_iterator()) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("shard-", 0) == 0 && entry.path().extension() == ".csv")
      for (auto& row : read_rows(entry.path())) {
        const size_t index = std::stoul(row[0]);
        if (index >= cells.size() || row[1] != cells[index].scene || row[2] != cells[index].filter ||
            row[3] != to_string(cells[index].mapping))
          input_error(entry.path().string(), "row of cell {} is not this grid's (a shard of another sweep?)",
                      index);
        rows[index] = row;
      }
  }
  if (rows.size() < cells.size())
    input_error(o.out_dir.string(), "has {} of the grid's {} cells; run the missing shards first",
                rows.size(), cells.size());
  std::string csv = kHeader,
              md = "| scene | filter | mapping | PSNR all | SSIM all | PSNR interior | PSNR band | "
                   "SSIM band |\n|---|---|---|---:|---:|---:|---:|---:|\n";
  std::vector<Panel> panels;
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [index, r] : rows) {
    csv += fmt::format("{},\"{}\",\"{}\",{},{},{},{},{},{},{},{},{},{},{}\n", r[0], r[1], r[2], r[3], r[4],
                       r[5], r[6], r[7], r[8], r[9], r[10], r[11], r[12], r[13]);
    md += fmt::format("| {} | `{}` | {} | {} | {} | {} | {} | {} |\n", r[1], r[2], r[3], r[4], r[5], r[6],
                      r[8], r[9]);
    out.push_back({{"cell", index},
                   {"scene", r[1]},
                   {"filter", r[2]},
                   {"mapping", r[3]},
                   {"psnr_all", r[4]},
                   {"ssim_all", r[5]},
                   {"psnr_interior", r[6]},
                   {"psnr_band", r[8]},
                   {"ssim_band", r[9]}});
    Image img = read_image((o.out_dir / r[13]).string(), ColorSpace::automatic).image;
    // Panels at most 256 px wide: box-reduced by an integer factor.
    const int f = std::max(1, (img.width() + 255) / 256);
    Image small(img.width() / f, img.height() / f);
    for (int y = 0; y < small.height(); ++y)
      for (int x = 0; x < small.width(); ++x) {
        Rgba acc{};
        for (int j = 0; j < f; ++j)
          for (int i = 0; i < f; ++i) acc += img.at(x * f + i, y * f + j);
        small.at(x, y) = acc * (1.0f / (f * f));
      }
    panels.push_back({std::move(small), fmt::format("{} {} {}", fs::path(r[1]).stem().string(), r[2], r[3]),
                      fmt::format("{} dB / {}; band {} dB", r[4], r[5], r[8])});
  }
  write_file_atomic((o.out_dir / "sweep.csv").string(), csv);
  write_file_atomic((o.out_dir / "sweep.md").string(), md);
  write_summary_page(o.out_dir, "splat study sweep", md, {});
  write_png(o.out_dir / "montage.png", make_montage(panels, 4));
  if (!o.quiet) std::cout << md;
  return out;
}

}  // namespace

nlohmann::json study_sweep(const SweepOptions& o) {
  std::vector<std::string> filters;
  for (const std::string& f : o.filters)
    for (const std::string& e : expand_braces(f)) {
      make_filter(e, "--filters");  // a bad SPEC fails before anything renders
      filters.push_back(e);
    }
  std::vector<Cell> cells;
  for (const std::string& s : o.scenes)
    for (const std::string& f : filters)
      for (const Mapping m : o.mappings)
        if (m == Mapping::backward || is_splattable(*make_filter(f, "--filters")))
          cells.push_back({cells.size(), s, f, m});
  if (cells.empty()) usage_error("--filters", "the grid has no cells (forward needs a splattable filter)");
  fs::create_directories(o.out_dir / "cells");
  if (o.merge) return merge(o, cells);

  std::string csv = kHeader;
  std::string current_scene;
  StudyReference ref;
  for (const Cell& c : cells) {
    if (c.index % o.shards != static_cast<size_t>(o.shard)) continue;
    const Scene scene = load_scene(c.scene, o.sets);
    if (c.scene != current_scene) {
      ref = study_reference(scene, o.spp, o.pixel, o.threads, o.quiet);
      write_png(o.out_dir / "cells" / (slug(fs::path(c.scene).stem().string()) + "-reference.png"),
                ref.render.color);
      current_scene = c.scene;
    }
    Stopwatch clock;
    Scene s = scene;
    s.render.mapping = c.mapping;
    const SceneRender r = render_scene(s, {c.filter, "--filters", o.threads, o.quiet});
    const double seconds = clock.seconds();
    write_png(o.out_dir / cell_image(c), r.color);
    const Comparison k =
        compare_images(display_values(r.color), ref.display, ref.distance, o.band, Luma::rec709);
    csv += fmt::format("{},\"{}\",\"{}\",{},{:.3f},{:.5f},{:.3f},{:.5f},{:.3f},{:.5f},{:.6g},{},{:.3f},{}\n",
                       c.index, c.scene, c.filter, to_string(c.mapping), k.all.psnr, k.all.ssim,
                       k.interior.psnr, k.interior.ssim, k.boundary.psnr, k.boundary.ssim, k.all.mse,
                       k.boundary.pixels, seconds, cell_image(c));
    if (!o.quiet)
      std::cerr << fmt::format("sweep: cell {} of {}: {} {} {}: {:.2f} dB\n", c.index + 1, cells.size(),
                               c.scene, c.filter, to_string(c.mapping), k.all.psnr);
  }
  // In parts/, as the other studies' shards keep theirs: the summary page lists the folder's own
  // files, so a merge's page is a run of one shard's.
  fs::create_directories(o.out_dir / "parts");
  write_file_atomic((o.out_dir / "parts" / fmt::format("shard-{}-of-{}.csv", o.shard, o.shards)).string(),
                    csv);
  if (o.shards == 1) return merge(o, cells);
  return {{"shard", o.shard}, {"shards", o.shards}};
}

}  // namespace splat
