/// `splat study kernels -o DIR` (issue "Studies", point 4):
///  - the paper's Fig. 1: 1D and 2D profiles of the sinc and of the Gaussian exp(-2 r^2) it is
///    set against, with their analytic spectra (sinc: the box |f| < 1/2; exp(-2 x^2):
///    exp(-pi^2 f^2 / 2), 0.29 at Nyquist);
///  - each registry filter's frequency response, measured through the renderer: the fitted
///    amplitude of a warped grating at output frequencies 0.05 .. 0.95 (above 1/2 it is aliasing);
///  - the grating table: passband gain (f < 1/2) and aliasing residual (f > 1/2) at frequencies
///    0.15 .. 0.9, minification 1, 2, 4, axis-aligned and rotated by 30 degrees, backward and
///    (for splattable kernels) forward. Every measured window is kept as a float EXR in
///    DIR/gratings/ so the table can be checked by an independent fit of the same outputs.

#include <cmath>
#include <iostream>

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "core/base/error.hpp"
#include "core/base/files.hpp"
#include "core/filters/filter_registry.hpp"
#include "core/filters/kernel1d.hpp"
#include "core/image/image_io.hpp"
#include "splat/forward/splatter.hpp"
#include "splat/studies/grating_measure.hpp"
#include "splat/studies/plot.hpp"
#include "splat/studies/study.hpp"
#include "splat/studies/summary_page.hpp"

namespace splat {

namespace fs = std::filesystem;

namespace {

double sinc(double x) {
  return x == 0 ? 1.0 : std::sin(M_PI * x) / (M_PI * x);
}

void write_fig1(const fs::path& dir, std::vector<std::string>& notes) {
  const WindowedSinc lanczos3(3, Window::lanczos);
  std::string csv = "x,sinc,lanczos3_sinc,gaussian_exp_m2x2\n";
  for (int k = -400; k <= 400; ++k) {
    const double x = k / 100.0;
    csv += fmt::format("{:.2f},{:.8f},{:.8f},{:.8f}\n", x, sinc(x),
                       std::abs(x) < 3 ? sinc(x) * sinc(x / 3) : 0.0, std::exp(-2 * x * x));
  }
  write_file_atomic((dir / "fig1_profiles.csv").string(), csv);
  Plot p;
  p.name = "fig1_profiles";
  p.title = "Fig. 1 (1D): the sinc against the Gaussian exp(-2x^2)";
  p.xlabel = "x (texels, J = I)";
  p.ylabel = "kernel value";
  p.series = {"'fig1_profiles.csv' skip 1 using 1:2 with lines lw 2 title 'sinc(x)'",
              "'fig1_profiles.csv' skip 1 using 1:3 with lines lw 2 dt 2 title 'sinc(x) sinc(x/3), |x| < 3'",
              "'fig1_profiles.csv' skip 1 using 1:4 with lines lw 2 title 'exp(-2x^2)'"};
  if (std::string note = write_plot(dir, p); !note.empty()) notes.push_back(note);

  // Spectra: the sinc's is the box; the Lanczos-windowed one by quadrature; the Gaussian's
  // exp(-pi^2 f^2 / 2) (Fourier transform of exp(-2 x^2), normalized to 1 at f = 0).
  std::string spec = "f,sinc,lanczos3_sinc,gaussian_exp_m2x2\n";
  for (int k = 0; k <= 150; ++k) {
    const double f = k / 100.0;
    double re = 0, norm = 0;
    for (int i = -30000; i <= 30000; ++i) {
      const double x = i / 10000.0, v = sinc(x) * sinc(x / 3);
      re += v * std::cos(2 * M_PI * f * x), norm += v;
    }
    spec += fmt::format("{:.2f},{},{:.8f},{:.8f}\n", f,
                        f < 0.5    ? 1
                        : f == 0.5 ? 0.5
                                   : 0,
                        re / norm, std::exp(-M_PI * M_PI * f * f / 2));
  }
  write_file_atomic((dir / "fig1_spectra.csv").string(), spec);
  p.name = "fig1_spectra";
  p.title = "Fig. 1 (spectra): the ideal low-pass sinc against the Gaussian exp(-2x^2)";
  p.xlabel = "frequency (cycles per texel)";
  p.ylabel = "gain";
  p.settings = {"set arrow from 0.5,graph 0 to 0.5,graph 1 nohead dashtype 2 lc rgb 'gray'"};
  p.series = {"'fig1_spectra.csv' skip 1 using 1:2 with lines lw 2 title 'sinc'",
              "'fig1_spectra.csv' skip 1 using 1:3 with lines lw 2 dt 2 title 'Lanczos-3 sinc'",
              "'fig1_spectra.csv' skip 1 using 1:4 with lines lw 2 title 'exp(-2x^2)'"};
  if (std::string note = write_plot(dir, p); !note.empty()) notes.push_back(note);

  // 2D: the separable sinc(s) sinc(t) and the radial exp(-2 r^2), as maps.
  for (const bool gauss : {false, true}) {
    std::string grid = "s,t,value\n";
    for (int j = -60; j <= 60; ++j) {
      for (int i = -60; i <= 60; ++i) {
        const double s = i / 20.0, t = j / 20.0;
        grid += fmt::format("{:.2f},{:.2f},{:.6f}\n", s, t,
                            gauss ? std::exp(-2 * (s * s + t * t)) : sinc(s) * sinc(t));
      }
      grid += "\n";
    }
    const std::string name = gauss ? "fig1_gaussian_2d" : "fig1_sinc_2d";
    write_file_atomic((dir / (name + ".csv")).string(), grid);
    Plot m;
    m.name = name;
    m.title = gauss ? "Fig. 1 (2D): exp(-2 r^2)" : "Fig. 1 (2D): sinc(s) sinc(t)";
    m.xlabel = "s (texels)";
    m.ylabel = "t (texels)";
    m.surface = true;
    m.width = 620;
    m.height = 560;
    m.settings = {"set view map", "set size ratio -1", "set cbrange [-0.25:1]",
                  "set palette defined (-0.25 'blue', 0 'white', 1 'red')", "unset key"};
    m.series = {fmt::format("'{}.csv' skip 1 using 1:2:3 with pm3d", name)};
    if (std::string note = write_plot(dir, m); !note.empty()) notes.push_back(note);
  }
}

struct Case {
  std::string filter;
  bool forward = false;
  double minification = 1, angle = 0, frequency = 0;
  std::string axis;  // "s": f along screen x, "t": along screen y
  GratingMeasure measure{0, 0};
};

std::string file_name(const std::string& spec) {
  std::string s;
  for (char c : spec) s += std::isalnum(static_cast<unsigned char>(c)) || c == '-' ? c : '_';
  return s;
}

}  // namespace

nlohmann::json study_kernels(const KernelStudyOptions& o) {
  fs::create_directories(o.out_dir / "gratings");
  std::vector<std::string> notes;  // plots gnuplot could not draw
  write_fig1(o.out_dir, notes);

  std::vector<std::string> filters = o.filters;
  if (filters.empty())
    for (const auto& e : filter_registry().entries())
      filters.push_back(e.name == "supersample" ? "supersample:n=8" : e.name);
  std::vector<std::pair<std::string, bool>> runs;  // (filter, forward)
  for (const std::string& f : filters) {
    const bool splattable = is_splattable(*make_filter(f, "--filters"));
    runs.emplace_back(f, false);
    if (o.forward && splattable) runs.emplace_back(f, true);
  }

  // The response curves (axis-aligned, along s) and the table's cases, measured in parallel;
  // each measurement runs on one thread, so the numbers do not depend on the thread count.
  std::vector<Case> response, table;
  for (const auto& [f, fwd] : runs)
    for (double m : {1.0, 2.0, 4.0}) {
      // A texture holds frequencies below 1/2 cycle per texel only: f_out / m < 1/2.
      for (int k = 1; k <= 19; ++k)
        if (k * 0.05 / m < 0.5) response.push_back({f, fwd, m, 0, k * 0.05, "s"});
      for (double angle : {0.0, 30.0})
        for (double freq : {0.15, 0.25, 0.35, 0.45, 0.6, 0.75, 0.9})
          if (freq / m < 0.5)
            for (const char* axis : {"s", "t"}) table.push_back({f, fwd, m, angle, freq, axis});
    }
  auto measure = [&](std::vector<Case>& cases, bool keep) {
    tbb::task_arena arena(o.threads > 0 ? o.threads : tbb::this_task_arena::max_concurrency());
    arena.execute([&] {
      tbb::parallel_for(size_t(0), cases.size(), [&](size_t i) {
        Case& c = cases[i];
        const Vec2 dir = c.axis == "s" ? Vec2(1, 0) : Vec2(0, 1);
        Image window;
        // u = m R(angle) x: the texture turned under the screen by `angle`, minified m times.
        const double a = c.angle * M_PI / 180;
        Mat2 rotation;
        rotation << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
        c.measure = measure_grating(c.filter, c.minification * rotation, c.frequency * dir, c.forward, 1,
                                    keep ? &window : nullptr);
        if (keep) {
          WriteOptions wo;
          wo.channels = 1;
          wo.metadata = {
              {"splat:filter", c.filter},
              {"splat:mapping", c.forward ? "forward" : "backward"},
              {"splat:frequency", fmt::format("{} {}", c.frequency * dir.x(), c.frequency * dir.y())},
              {"splat:input_amplitude", fmt::format("{}", kGratingAmplitude)},
              {"splat:window_origin", fmt::format("{} {}", kGratingMargin, kGratingMargin)}};
          write_image((o.out_dir / "gratings" /
                       fmt::format("{}-{}-m{}-a{}-f{:.2f}-{}.exr", file_name(c.filter),
                                   c.forward ? "fwd" : "bwd", c.minification, c.angle, c.frequency, c.axis))
                          .string(),
                      window, wo);
        }
      });
    });
  };
  measure(response, false);
  measure(table, true);

  auto run_name = [](const std::string& f, bool fwd) { return f + (fwd ? " (forward)" : ""); };
  // Response curves: one CSV and one plot per minification, a column per filter and mapping.
  for (double m : {1.0, 2.0, 4.0}) {
    const std::string name = fmt::format("frequency_response_m{}", m);
    std::string csv = "f";
    for (const auto& [f, fwd] : runs) csv += "," + run_name(f, fwd);
    csv += "\n";
    for (int k = 1; k <= 19; ++k) {
      csv += fmt::format("{:.2f}", k * 0.05);
      if (k * 0.05 / m >= 0.5) break;
      for (const Case& c : response)
        if (c.minification == m && std::abs(c.frequency - k * 0.05) < 1e-9)
          csv += fmt::format(",{:.6f}", c.measure.gain);
      csv += "\n";
    }
    write_file_atomic((o.out_dir / (name + ".csv")).string(), csv);
    Plot p;
    p.name = name;
    p.title =
        fmt::format("Measured frequency response, minification {} (above 1/2 cycle per pixel: aliasing)", m);
    p.xlabel = "output frequency f (cycles per pixel)";
    p.ylabel = "fitted amplitude / input amplitude";
    p.settings = {"set yrange [0:1.3]",
                  "set arrow from 0.5,graph 0 to 0.5,graph 1 nohead dashtype 2 lc rgb 'gray'"};
    for (size_t r = 0; r < runs.size(); ++r)
      p.series.push_back(fmt::format("'{}.csv' skip 1 using 1:{} with linespoints {}title {}", name, r + 2,
                                     runs[r].second ? "dt 2 " : "",
                                     gnuplot_quote(run_name(runs[r].first, runs[r].second))));
    if (std::string note = write_plot(o.out_dir, p); !note.empty()) notes.push_back(note);
  }

  // The table: every case, and a summary per filter, mapping and minification.
  std::string csv = "filter,mapping,minification,angle_deg,axis,frequency,measure,value,file\n";
  nlohmann::json rows = nlohmann::json::array();
  for (const Case& c : table) {
    const bool pass = c.frequency < 0.5;
    const double v = pass ? c.measure.gain : c.measure.residual;
    const std::string file =
        fmt::format("gratings/{}-{}-m{}-a{}-f{:.2f}-{}.exr", file_name(c.filter), c.forward ? "fwd" : "bwd",
                    c.minification, c.angle, c.frequency, c.axis);
    csv +=
        fmt::format("\"{}\",{},{},{},{},{:.2f},{},{:.6f},{}\n", c.filter, c.forward ? "forward" : "backward",
                    c.minification, c.angle, c.axis, c.frequency, pass ? "gain" : "residual", v, file);
    rows.push_back({{"filter", c.filter},
                    {"mapping", c.forward ? "forward" : "backward"},
                    {"minification", c.minification},
                    {"angle_deg", c.angle},
                    {"axis", c.axis},
                    {"frequency", c.frequency},
                    {"measure", pass ? "gain" : "residual"},
                    {"value", v},
                    {"file", file}});
  }
  write_file_atomic((o.out_dir / "grating_table.csv").string(), csv);
  std::string md =
      "# Kernel study: grating table\n\nMeasured through the renderer (`splat warp` code paths) on 128 x 128 "
      "outputs, fitted over the inner 108 x 108. Gain: fitted amplitude / input amplitude (ideal 1). "
      "Residual: RMS "
      "about the mean / input RMS (ideal 0). Means over both screen axes and both orientations (0 and 30 "
      "degrees); \"-\": above 1/2 cycle per texel, which no texture holds. Every case is in "
      "`grating_table.csv`, its output window in `gratings/`.\n\n"
      "| filter | mapping | min. | gain 0.15 | gain 0.25 | gain 0.35 | gain 0.45 | resid. 0.6 | resid. 0.75 "
      "| resid. 0.9 "
      "|\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& [f, fwd] : runs)
    for (double m : {1.0, 2.0, 4.0}) {
      md += fmt::format("| `{}` | {} | {} |", f, fwd ? "forward" : "backward", m);
      for (double freq : {0.15, 0.25, 0.35, 0.45, 0.6, 0.75, 0.9}) {
        double sum = 0;
        int n = 0;
        for (const Case& c : table)
          if (c.filter == f && c.forward == fwd && c.minification == m && std::abs(c.frequency - freq) < 1e-9)
            sum += freq < 0.5 ? c.measure.gain : c.measure.residual, ++n;
        md += n ? fmt::format(" {:.3f} |", sum / n) : std::string(" - |");
      }
      md += "\n";
    }
  md +=
      "\nPlots: `fig1_profiles.png`, `fig1_spectra.png`, `fig1_sinc_2d.png`, `fig1_gaussian_2d.png`, "
      "`frequency_response_m{1,2,4}.png` (each with its `.gp` and `.csv`).\n";
  write_file_atomic((o.out_dir / "grating_table.md").string(), md);
  nlohmann::json summary = {{"filters", filters}, {"cases", rows}};
  write_file_atomic((o.out_dir / "summary.json").string(),
                    summary.dump(1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
  // Last, so that the page lists every file the study wrote.
  write_summary_page(o.out_dir, "splat study kernels", md, notes);
  std::cout << md;
  return summary;
}

}  // namespace splat
