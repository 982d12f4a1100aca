# `splat bench`: timings of the tool's own stages against peers measured in the same run. It
# spawns the tool (/proc/self/exe), so only the executable links it.
add_library(splat_bench OBJECT cli_bench.cpp bench_render.cpp bench_start.cpp)
target_link_libraries(splat_bench PUBLIC splat_studies CLI11::CLI11 PRIVATE splat_warnings)
