# core/: images, textures, filters and their registry, footprints, homographies, metrics.
# It depends on no other folder of the project.
splat_add_library(splat_core
  params.cpp color.cpp image.cpp image_io.cpp texture.cpp kernel1d.cpp footprint.cpp homography.cpp
  cpu_dispatch.cpp sinc_batch.cpp block_sum.cpp filter.cpp filter_registry.cpp procedural.cpp metrics.cpp
  grating.cpp files.cpp pixel_window.cpp ssim.cpp suggest.cpp distance.cpp boundary.cpp comparison.cpp
  filters/trilinear.cpp filters/oiio_texture.cpp filters/supersample.cpp filters/kernel_table.cpp filters/kernel_jinc.cpp text.cpp
  io/file_pixels.cpp io/png_file.cpp io/jpeg_file.cpp io/tiff_file.cpp io/exr_file.cpp io/oiio_module.cpp)
target_link_libraries(splat_core PUBLIC Eigen3::Eigen TBB::tbb fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE PNG::PNG JPEG::JPEG TIFF::TIFF OpenEXR::OpenEXR Freetype::Freetype ${CMAKE_DL_LIBS})

# OpenImageIO as a module opened on demand (core/io/oiio_module.hpp): build/lib/splat/splat_oiio.so,
# installed to LIBDIR/splat. It links no splat library; file_pixels.cpp is compiled into both.
add_library(splat_oiio MODULE io/oiio/module.cpp io/file_pixels.cpp)
target_include_directories(splat_oiio PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(splat_oiio PRIVATE OpenImageIO::OpenImageIO fmt::fmt splat_warnings)
set_target_properties(splat_oiio PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/splat)
add_dependencies(splat_core splat_oiio)
# The batched lookups vectorize only where float min and max may be formed (no result changes).
set_source_files_properties(sinc_batch.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
