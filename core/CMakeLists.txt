# core/: images, textures, filters and their registry, footprints, homographies, metrics.
# It depends on no other folder of the project.
splat_add_library(splat_core
  params.cpp color.cpp image.cpp image_io.cpp texture.cpp kernel1d.cpp footprint.cpp homography.cpp
  cpu_dispatch.cpp sinc_batch.cpp block_sum.cpp filter.cpp filter_registry.cpp procedural.cpp metrics.cpp
  grating.cpp files.cpp ssim.cpp suggest.cpp distance.cpp boundary.cpp comparison.cpp
  filters/trilinear.cpp filters/oiio_texture.cpp filters/supersample.cpp)
target_link_libraries(splat_core PUBLIC Eigen3::Eigen OpenImageIO::OpenImageIO TBB::tbb fmt::fmt
  nlohmann_json::nlohmann_json)
# The batched lookups vectorize only where float min and max may be formed (no result changes).
set_source_files_properties(sinc_batch.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
