add_library(splat_core
  color.hpp error.hpp linalg.hpp parallel.hpp registry.hpp homography_map.hpp
  params.cpp color.cpp image.cpp image_io.cpp texture.cpp kernel1d.cpp footprint.cpp homography.cpp
  sinc_batch.cpp block_sum.cpp filter.cpp filter_registry.cpp procedural.cpp metrics.cpp grating.cpp files.cpp
  ssim.cpp distance.cpp boundary.cpp comparison.cpp
  filters/trilinear.cpp filters/oiio_texture.cpp filters/supersample.cpp)
target_include_directories(splat_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(splat_core PUBLIC Eigen3::Eigen OpenImageIO::OpenImageIO TBB::tbb fmt::fmt
  nlohmann_json::nlohmann_json)
# The batched lookups vectorize only where float min and max may be formed (no result changes).
set_source_files_properties(sinc_batch.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
