#include "splat/studies/plot.hpp"

#include <cstdlib>

#include <fmt/format.h>

#include "core/base/error.hpp"
#include "core/base/files.hpp"

namespace splat {

namespace fs = std::filesystem;

std::string gnuplot_quote(const std::string& text) {
  std::string s = "'";
  for (char c : text) s += c == '\'' ? std::string("''") : std::string(1, c);
  return s + "'";
}

namespace {

std::string shell_quote(const std::string& text) {
  std::string s = "'";
  for (char c : text) s += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return s + "'";
}

}  // namespace

std::string write_plot(const fs::path& dir, const Plot& p) {
  std::string gp = fmt::format(
      "# made by splat; restyle and run again with: gnuplot {}.gp\n"
      "set terminal pngcairo size {},{} enhanced font 'DejaVu Sans,11'\n"
      "set output '{}.png'\n"
      "set datafile separator ','\n"
      "set title {}\nset xlabel {}\nset ylabel {}\n"
      "set grid\nset key outside right top\n",
      p.name, p.width, p.height, p.name, gnuplot_quote(p.title), gnuplot_quote(p.xlabel),
      gnuplot_quote(p.ylabel));
  for (const std::string& s : p.settings) gp += s + "\n";
  gp += p.surface ? "splot " : "plot ";
  for (size_t i = 0; i < p.series.size(); ++i) gp += (i ? ", \\\n     " : "") + p.series[i];
  gp += "\n";
  write_file_atomic((dir / (p.name + ".gp")).string(), gp);
  const std::string cmd = fmt::format("cd {} && gnuplot {} > {} 2>&1", shell_quote(dir.string()),
                                      shell_quote(p.name + ".gp"), shell_quote(p.name + ".log"));
  const int status = std::system(cmd.c_str());
  if (status != 0)
    return fmt::format(
        "`{0}.png`: gnuplot failed or is not installed (Debian's gnuplot-nox; `.ci/setup` installs "
        "it), see `{0}.log`; `{0}.gp` and its data are written: `gnuplot {0}.gp` draws it",
        p.name);
  fs::remove(dir / (p.name + ".log"));
  return "";
}

}  // namespace splat
