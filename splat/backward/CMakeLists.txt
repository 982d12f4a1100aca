# Backward mapping: each pixel mapped into the texture through its face's homography, filtered.
splat_add_library(splat_backward backward.cpp mesh_map.cpp scene_backward.cpp)
target_link_libraries(splat_backward PUBLIC splat_scene)
