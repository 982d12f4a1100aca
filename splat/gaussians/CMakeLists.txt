# Gaussian splat scenes (3DGS): projection, spherical harmonics, front-to-back compositing, the
# screen-space filters, and their reference.
splat_add_library(splat_gaussians composite_affine.cpp composite_rays.cpp gaussian_filter.cpp project_gaussians.cpp
                  render_gaussians.cpp)
target_link_libraries(splat_gaussians PUBLIC splat_scene)
