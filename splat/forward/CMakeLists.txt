# Forward mapping: texels to surface samples, splatted with their Jacobian-scaled kernels into
# per-pixel sums (SIMD offsets and adds), normalized; and the forward 2D warp.
splat_add_library(splat_forward surface_samples.cpp face_chart.cpp face_levels.cpp face_map.cpp surfel_samples.cpp texture_reconstruction.cpp splatter.cpp splat_tiles.cpp splat_normalize.cpp splat_sums.cpp exact_offsets.cpp
  forward_warp.cpp scene_forward.cpp)
target_link_libraries(splat_forward PUBLIC splat_scene)
