# The command-line tool. Only it links CLI11 and replaces operator new (huge_new.cpp).
add_executable(splat main.cpp huge_new.cpp cli_render.cpp cli_warp.cpp cli_texture.cpp cli_bench.cpp
  cli_reference.cpp cli_compare.cpp cli_study.cpp cli_batch.cpp cli_points.cpp cli_scene.cpp bench_render.cpp
  bench_start.cpp)
target_link_libraries(splat PRIVATE splat_studies CLI11::CLI11 splat_warnings)
# The tool lands in build/bin/splat (build/splat is the folder of this directory).
set_target_properties(splat PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
