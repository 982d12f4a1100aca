# mesh/: OpenMesh loading, shapes, UVs, the rasterizer (issue 3). It depends on core only.
add_library(splat_mesh INTERFACE)
target_link_libraries(splat_mesh INTERFACE splat_core OpenMeshCore)
