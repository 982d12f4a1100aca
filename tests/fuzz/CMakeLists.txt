# libFuzzer targets; configured only with -DSPLAT_FUZZ=ON and clang (see .ci/fuzz).
# They link the scene library alone (scene files, the mesh library and core), not the renderers,
# so the sanitized build for CI's smoke run stays short.
foreach(target fuzz_scene fuzz_spec fuzz_mesh fuzz_gltf fuzz_assimp fuzz_image fuzz_points fuzz_gaussians)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE splat_scene)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
