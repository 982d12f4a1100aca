# The subcommands and the command line that runs them, as objects linked whole: each cli_*.cpp
# registers its subcommand (commands.hpp), so adding one is its file and a line here. The tool
# links them with the bench's (splat/bench); the Python module links them alone (splat.run).
add_library(splat_commands OBJECT command_line.cpp cli_render.cpp cli_warp.cpp cli_texture.cpp
  cli_reference.cpp cli_compare.cpp cli_study.cpp cli_batch.cpp cli_points.cpp cli_scene.cpp)
target_link_libraries(splat_commands PUBLIC splat_jobs splat_studies CLI11::CLI11 PRIVATE splat_warnings)
set_target_properties(splat_commands PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The tool. Only it replaces operator new (huge_new.cpp).
add_executable(splat main.cpp huge_new.cpp)
target_link_libraries(splat PRIVATE splat_commands splat_bench splat_warnings)
# The tool lands in build/bin/splat (build/splat is the folder of this directory).
set_target_properties(splat PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
