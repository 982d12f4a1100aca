# libFuzzer targets; configured only with -DSPLAT_FUZZ=ON and clang (see .ci/fuzz).
# They link the parsers alone (the scene files, the mesh library and core), not the renderers,
# so the sanitized build for CI's smoke run stays short.
add_library(splat_fuzz_parse STATIC ${PROJECT_SOURCE_DIR}/splat/scene.cpp ${PROJECT_SOURCE_DIR}/splat/json_reader.cpp)
target_include_directories(splat_fuzz_parse PUBLIC ${PROJECT_SOURCE_DIR}/splat)
target_link_libraries(splat_fuzz_parse PUBLIC splat_mesh)
foreach(target fuzz_scene fuzz_spec fuzz_mesh)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE splat_fuzz_parse)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
