# mesh/: the data types (data/), the file readers (io/: OpenMesh's formats, glTF, PLY clouds and
# Gaussians, Assimp's), the procedural shapes, UVs and triangulation (shape/), the camera (camera/),
# the rasterizers (raster/) and the surfels' level of detail (lod/). It depends on core only.
splat_add_library(splat_mesh
  data/triangle_mesh.cpp data/connectivity.cpp data/point_cloud.cpp data/gaussian_cloud.cpp
  io/load.cpp io/obj.cpp io/off.cpp io/ply_mesh.cpp io/materials.cpp io/gltf.cpp io/ply_file.cpp io/point_cloud.cpp io/point_cloud_text.cpp
  io/gaussian_cloud.cpp io/capture_cameras.cpp io/assimp_child.cpp io/assimp_file.cpp io/assimp_module.cpp
  io/model_parts.cpp
  shape/shapes.cpp shape/uv.cpp shape/triangulate.cpp
  camera/camera.cpp
  raster/raster.cpp raster/surfel_raster.cpp
  lod/surfel_tree.cpp)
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
