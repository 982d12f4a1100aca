add_library(splat_render backward.cpp splat_sums.cpp exact_offsets.cpp json_reader.cpp scene.cpp scene_objects.cpp mesh_map.cpp scene_render.cpp splatter.cpp forward_warp.cpp forward_render.cpp surface_samples.cpp reference.cpp grating_measure.cpp aov_images.cpp plot.cpp montage.cpp study_common.cpp study_boundary.cpp study_kernels.cpp study_sweep.cpp study_figure2.cpp)
target_include_directories(splat_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(splat_render PUBLIC splat_mesh splat_core)

add_executable(splat main.cpp huge_new.cpp cli_render.cpp cli_warp.cpp cli_texture.cpp cli_bench.cpp cli_reference.cpp cli_compare.cpp cli_study.cpp bench_render.cpp)
target_link_libraries(splat PRIVATE splat_render CLI11::CLI11)
# The tool lands in build/bin/splat (build/splat is the folder of this directory).
set_target_properties(splat PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
