# mesh/: OpenMesh loading, shapes, UVs, camera, rasterizer. It depends on core only.
add_library(splat_mesh triangle_mesh.cpp load.cpp shapes.cpp uv.cpp camera.cpp raster.cpp)
target_include_directories(splat_mesh PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(splat_mesh PUBLIC splat_core OpenMeshCore)
