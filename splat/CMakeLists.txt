# splat/: the renderers over core/ and mesh/, one library a folder, in the order data flows:
# scene -> backward, forward, gaussians -> render, reference -> jobs, studies -> bench, app (the tool).
add_subdirectory(scene)
add_subdirectory(gaussians)
add_subdirectory(backward)
add_subdirectory(forward)
add_subdirectory(render)
add_subdirectory(reference)
add_subdirectory(jobs)
add_subdirectory(studies)
add_subdirectory(bench)
add_subdirectory(app)

# splat::splat: every library, for projects that find_package(splat) (and the tests).
add_library(splat_all INTERFACE)
target_link_libraries(splat_all INTERFACE splat_jobs splat_studies splat_render splat_reference splat_forward
  splat_backward splat_gaussians splat_scene splat_mesh splat_core)
set_target_properties(splat_all PROPERTIES EXPORT_NAME splat)
add_library(splat::splat ALIAS splat_all)
