# mesh/: OpenMesh loading, shapes, UVs, camera, rasterizer. It depends on core only.
splat_add_library(splat_mesh triangle_mesh.cpp triangulate.cpp materials.cpp gltf.cpp load.cpp shapes.cpp uv.cpp camera.cpp raster.cpp ply_file.cpp point_cloud.cpp point_cloud_text.cpp gaussian_cloud.cpp capture_cameras.cpp surfel_raster.cpp surfel_tree.cpp)
target_link_libraries(splat_mesh PUBLIC splat_core OpenMeshCore PRIVATE TinyGLTF::TinyGLTF nanoflann::nanoflann)
