#pragma once
/// `splat bench start`: what a call costs before it does anything, against ImageMagick and
/// oiiotool in the same run: `splat --version`, `splat --help`, a 64x48 render of a shipped
/// scene to PNG and the same render with the `oiio` filter (the one case that opens
/// OpenImageIO's module), beside `convert -version` and `oiiotool --version`. Each command runs
/// --runs times, interleaved round by round; the median wall time and the peak RSS are reported.

#include <functional>

#include <CLI/CLI.hpp>

namespace splat {

/// Registers `bench start` under `bench`; the function runs it (exit code).
std::function<int()> add_bench_start(CLI::App* bench);

}  // namespace splat
