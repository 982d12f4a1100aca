include(doctest)

# Three executables, whose test cases ctest labels by their doctest suite: `unit` (the libraries,
# in process), `e2e` (those that launch the tool) and `oiio` (the libraries against OpenImageIO):
# `ctest -L unit`, `ctest -L e2e`, `ctest -L oiio`. The tests' folders mirror the sources':
# tests/core/<wing>/, tests/mesh/, tests/splat/<folder>/ (test_library.cpp: the whole API).
set(SPLAT_UNIT_TESTS
  core/base/test_params.cpp core/base/test_files.cpp core/base/test_parallel.cpp
  core/geometry/test_footprint.cpp core/geometry/test_homography.cpp core/image/test_image_io.cpp
  core/texture/test_texture.cpp core/filters/test_kernel1d.cpp core/filters/test_kernels.cpp
  core/filters/test_filters.cpp core/filters/test_frequency.cpp core/filters/test_jinc.cpp
  core/measure/test_metrics.cpp mesh/test_mesh.cpp mesh/test_raster.cpp mesh/test_polygons.cpp
  mesh/test_materials.cpp mesh/test_gltf.cpp mesh/test_assimp.cpp mesh/test_vertex_colors.cpp mesh/test_gaussian_cloud.cpp splat/scene/test_scene.cpp
  splat/scene/test_model_scene.cpp splat/scene/test_point_cloud.cpp splat/scene/test_object_cache.cpp splat/forward/test_forward.cpp
  splat/forward/test_forward_render.cpp splat/forward/test_level_of_detail.cpp
  splat/forward/test_every_scale.cpp splat/forward/test_splat_prepare.cpp splat/forward/test_face_sampler.cpp splat/reference/test_reference.cpp splat/render/test_window.cpp
  splat/gaussians/test_gaussians.cpp splat/gaussians/test_composite_affine.cpp
  splat/gaussians/test_composite_rays.cpp splat/gaussians/test_project_gaussians.cpp
  splat/app/test_batch.cpp splat/jobs/test_jobs.cpp test_library.cpp)
set(SPLAT_E2E_TESTS
  core/image/test_oiio_module.cpp splat/app/test_cli.cpp splat/app/test_bad_input.cpp
  splat/app/test_batch_jobs.cpp splat/app/test_e2e_renders.cpp splat/studies/test_studies.cpp)

# The own image formats against OpenImageIO itself: the one test executable that links it (a
# program linking it pays 0.5 s at start, so every other test stays without).
set(SPLAT_OIIO_TESTS core/image/test_image_formats.cpp)

foreach(suite unit e2e oiio)
  string(TOUPPER ${suite} _list)
  add_executable(splat_${suite}_tests test_main.cpp helpers.cpp ${SPLAT_${_list}_TESTS})
  target_link_libraries(splat_${suite}_tests PRIVATE splat::splat doctest::doctest OpenEXR::OpenEXR splat_warnings)
  target_include_directories(splat_${suite}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # "helpers.hpp"
  target_compile_definitions(splat_${suite}_tests PRIVATE SPLAT_EXE="$<TARGET_FILE:splat>"
    SPLAT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(splat_${suite}_tests splat)
  # A test that could not check what it is for on this machine says "SKIPPED:" (test::fast_build).
  doctest_discover_tests(splat_${suite}_tests PROPERTIES LABELS ${suite} SKIP_REGULAR_EXPRESSION "SKIPPED:")
endforeach()

target_link_libraries(splat_oiio_tests PRIVATE OpenImageIO::OpenImageIO)

# ctest takes a test's name as a CMake list, so a ';' in a doctest name splits it into tests whose
# filters match nothing and pass without running anything: refused here, on every edit of a test
# file (each is a configure dependency), not only on a fresh configure.

foreach(_source IN LISTS SPLAT_UNIT_TESTS SPLAT_E2E_TESTS SPLAT_OIIO_TESTS)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_source})
  file(READ ${_source} _text)
  string(REGEX MATCH "TEST_CASE[A-Z_]*\\([ \n]*\"[^\"]*;[^\"]*\"" _bad "${_text}")
  if(_bad)
    message(FATAL_ERROR "${_source}: a test name holds ';', which ctest would split: ${_bad}")
  endif()
endforeach()

# core/'s wings include only downward (docs/design.md, "Layout").
add_test(NAME "core wings include only downward" COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tools/check-core-wings
  ${PROJECT_SOURCE_DIR}/core)
set_tests_properties("core wings include only downward" PROPERTIES LABELS unit)

# The Python module's tests (unittest), one ctest a class, label `python`: run from tests/python
# (not the repository's root, whose splat/ folder would import as an empty namespace package
# ahead of nothing else), with build/python on PYTHONPATH.
if(SPLAT_PYTHON)
  # Under the sanitizers (.ci/sanitize) the extension is instrumented but python3 is not: ASan's
  # runtime must be loaded first, so the interpreter starts with it (and UBSan's) preloaded.
  set(_preload "")
  if(SPLAT_SANITIZE)
    foreach(_runtime libasan.so libubsan.so)
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${_runtime} OUTPUT_VARIABLE _path
        OUTPUT_STRIP_TRAILING_WHITESPACE)
      list(APPEND _preload ${_path})
    endforeach()
    list(JOIN _preload ":" _preload)
    set(_preload ";LD_PRELOAD=${_preload}")
  endif()
  foreach(_class RenderEqualsCli WarpEqualsCli TableKernels ErrorsAndApi Examples OptionParity Gaussians GaussianImages Windows
    Distributed RealCluster StudyPageInBrowser)
    add_test(NAME "python: ${_class}" COMMAND ${SPLAT_PYTHON_EXECUTABLE} -m unittest -v test_splat.${_class}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties("python: ${_class}" PROPERTIES LABELS python ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SPLAT_EXE=$<TARGET_FILE:splat>;SPLAT_SOURCE_DIR=${PROJECT_SOURCE_DIR}${_preload}")
  endforeach()
endif()
