#pragma once
/// Plots through gnuplot (issue: a real plotting tool, never hand-drawn pixels). Each plot is a
/// script NAME.gp written beside its data and run from that folder to make NAME.png, so a user
/// can restyle it and run `gnuplot NAME.gp` again.

#include <filesystem>
#include <string>
#include <vector>

namespace splat {

struct Plot {
  std::string name;  ///< NAME.gp makes NAME.png
  std::string title, xlabel, ylabel;
  std::vector<std::string> settings;  ///< extra gnuplot commands: "set logscale y", ranges
  std::vector<std::string> series;    ///< plot clauses: "'data.csv' skip 1 using 1:2 with lines title 'x'"
  bool surface = false;               ///< splot (a map) instead of plot
  int width = 900, height = 560;
};

/// Writes DIR/NAME.gp and runs gnuplot on it. Returns "" when NAME.png is drawn, else a note
/// saying why not (gnuplot missing or failing, its messages in DIR/NAME.log), for the study's
/// summary: a study without its plots still writes everything else.
[[nodiscard]] std::string write_plot(const std::filesystem::path& dir, const Plot& plot);

/// A gnuplot single-quoted string.
std::string gnuplot_quote(const std::string& text);

}  // namespace splat
