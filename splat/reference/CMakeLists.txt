# The supersampled reference of a scene.
splat_add_library(splat_reference reference.cpp)
target_link_libraries(splat_reference PUBLIC splat_backward splat_gaussians)
