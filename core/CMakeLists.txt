# core/: one library in wings that include only downward, base < geometry < image < texture <
# filters < measure (tests/tools/check-core-wings). It depends on no other folder of the project.
splat_add_library(splat_core
  base/params.cpp image/color.cpp image/image.cpp image/image_io.cpp texture/texture.cpp filters/kernel1d.cpp geometry/footprint.cpp geometry/homography.cpp
  base/cpu_dispatch.cpp filters/sinc_batch.cpp image/block_sum.cpp filters/filter.cpp filters/filter_registry.cpp texture/procedural.cpp measure/metrics.cpp
  measure/grating.cpp base/files.cpp geometry/pixel_window.cpp measure/ssim.cpp base/suggest.cpp measure/distance.cpp measure/boundary.cpp measure/comparison.cpp
  filters/trilinear.cpp filters/oiio_texture.cpp filters/supersample.cpp filters/kernel_table.cpp filters/kernel_jinc.cpp image/text.cpp
  image/io/file_pixels.cpp image/io/png_file.cpp image/io/jpeg_file.cpp image/io/tiff_file.cpp image/io/exr_file.cpp image/io/oiio_module.cpp)
target_link_libraries(splat_core PUBLIC Eigen3::Eigen TBB::tbb fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE PNG::PNG JPEG::JPEG TIFF::TIFF OpenEXR::OpenEXR Freetype::Freetype ${CMAKE_DL_LIBS})

# OpenImageIO as a module opened on demand (core/image/io/oiio_module.hpp): build/lib/splat/splat_oiio.so,
# installed to LIBDIR/splat. It links no splat library; image/io/file_pixels.cpp is compiled into both.
add_library(splat_oiio MODULE image/io/oiio/module.cpp image/io/file_pixels.cpp)
target_include_directories(splat_oiio PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(splat_oiio PRIVATE OpenImageIO::OpenImageIO fmt::fmt splat_warnings)
set_target_properties(splat_oiio PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib/splat)
add_dependencies(splat_core splat_oiio)
# The batched lookups vectorize only where float min and max may be formed (no result changes).
set_source_files_properties(filters/sinc_batch.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
