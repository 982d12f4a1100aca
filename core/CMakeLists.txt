# core/: one library in wings that include only downward, base < geometry < image < texture <
# filters < measure (tests/tools/check-core-wings). It depends on no other folder of the project.
splat_add_library(splat_core
  base/cpu_dispatch.cpp base/files.cpp base/input_files.cpp base/params.cpp base/plugin.cpp base/suggest.cpp base/warnings.cpp
  geometry/footprint.cpp geometry/homography.cpp geometry/pixel_window.cpp
  image/block_sum.cpp image/color.cpp image/image.cpp image/image_io.cpp image/text.cpp
  image/io/exr_file.cpp image/io/file_pixels.cpp image/io/jpeg_file.cpp image/io/oiio_module.cpp
  image/io/tiled_exr_file.cpp
  image/io/png_file.cpp image/io/tiff_file.cpp
  texture/procedural.cpp texture/texture.cpp
  filters/filter.cpp filters/filter_entry.cpp filters/filter_registry.cpp filters/kernel1d.cpp
  filters/kernel_ewa.cpp filters/kernel_gaussian.cpp filters/kernel_jinc.cpp filters/kernel_jsinc.cpp
  filters/kernel_jsinc_aniso.cpp filters/kernel_table.cpp filters/kernel_tent_box.cpp
  filters/oiio_texture.cpp filters/sinc_batch.cpp filters/sinc_tables.cpp filters/supersample.cpp
  filters/trilinear.cpp
  measure/boundary.cpp measure/comparison.cpp measure/distance.cpp measure/grating.cpp measure/metrics.cpp
  measure/ssim.cpp)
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
