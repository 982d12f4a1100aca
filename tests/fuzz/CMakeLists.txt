# libFuzzer targets; configured only with -DSPLAT_FUZZ=ON and clang (see .ci/fuzz).
foreach(target fuzz_scene fuzz_spec fuzz_mesh)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE splat_render)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
