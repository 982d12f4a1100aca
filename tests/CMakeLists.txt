include(doctest)

add_executable(splat_tests
  test_main.cpp helpers.cpp
  test_params.cpp test_kernel1d.cpp test_footprint.cpp test_homography.cpp test_image_io.cpp
  test_texture.cpp test_kernels.cpp test_filters.cpp test_frequency.cpp test_cli.cpp
  test_mesh.cpp test_raster.cpp test_scene.cpp test_forward.cpp test_forward_render.cpp
  test_metrics.cpp test_reference.cpp test_studies.cpp test_bad_input.cpp test_files.cpp
  test_parallel.cpp test_batch.cpp)
target_link_libraries(splat_tests PRIVATE splat_render doctest::doctest)
target_compile_definitions(splat_tests PRIVATE SPLAT_EXE="$<TARGET_FILE:splat>" SPLAT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(splat_tests splat)
doctest_discover_tests(splat_tests)
