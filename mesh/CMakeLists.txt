# mesh/: OpenMesh loading, shapes, UVs, camera, rasterizer. It depends on core only.
splat_add_library(splat_mesh triangle_mesh.cpp connectivity.cpp triangulate.cpp materials.cpp gltf.cpp load.cpp shapes.cpp uv.cpp camera.cpp raster.cpp ply_file.cpp point_cloud.cpp point_cloud_text.cpp gaussian_cloud.cpp capture_cameras.cpp surfel_raster.cpp surfel_tree.cpp
  io/assimp_child.cpp io/assimp_file.cpp io/assimp_module.cpp io/model_parts.cpp)
target_link_libraries(splat_mesh PUBLIC splat_core OpenMeshCore PRIVATE TinyGLTF::TinyGLTF nanoflann::nanoflann)

# Assimp as a module opened on demand (mesh/io/assimp_module.hpp): build/lib/splat/splat_assimp.so,
# installed to LIBDIR/splat. It links no splat library; stb_image decodes its embedded textures.
find_library(SPLAT_STB_LIBRARY stb REQUIRED)
add_library(splat_assimp MODULE io/assimp/module.cpp)
target_include_directories(splat_assimp PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(splat_assimp PRIVATE assimp::assimp ${SPLAT_STB_LIBRARY} splat_warnings)
set_target_properties(splat_assimp PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/splat)
add_dependencies(splat_mesh splat_assimp)
