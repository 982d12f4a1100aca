#pragma once
/// `splat bench render`: the renderer's goals (the performance issue), each a ratio measured in
/// one run on this machine: backward lookups per second per thread against OIIO's TextureSystem,
/// forward splats per second, forward against backward time, 2 threads against 1, time against
/// pixels and texels over three sizes (the fitted exponent), and peak memory per pixel beyond
/// the texture pyramid. Every number comes from a child `splat render --stats-json` and its
/// rusage, so each is the tool as a user runs it.

#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace splat {

/// Registers `bench render` under `bench`; the function runs it (exit code).
std::function<int()> add_bench_render(CLI::App* bench);

}  // namespace splat
