# One entry to both renderers (render_scene), and a render's AOVs as pictures.
splat_add_library(splat_render render_scene.cpp aov_images.cpp warp.cpp interior_agreement.cpp)
target_link_libraries(splat_render PUBLIC splat_backward splat_forward splat_gaussians)
