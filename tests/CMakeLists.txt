include(doctest)

# Three executables, whose test cases ctest labels by their doctest suite: `unit` (the libraries,
# in process), `e2e` (those that launch the tool) and `oiio` (the libraries against OpenImageIO):
# `ctest -L unit`, `ctest -L e2e`, `ctest -L oiio`.
set(SPLAT_UNIT_TESTS
  test_params.cpp test_kernel1d.cpp test_footprint.cpp test_homography.cpp test_image_io.cpp
  test_texture.cpp test_kernels.cpp test_filters.cpp test_frequency.cpp test_jinc.cpp test_point_cloud.cpp test_mesh.cpp test_raster.cpp
  test_scene.cpp test_forward.cpp test_forward_render.cpp test_metrics.cpp test_reference.cpp
  test_files.cpp test_parallel.cpp test_batch.cpp test_library.cpp test_polygons.cpp test_materials.cpp test_gltf.cpp test_model_scene.cpp test_vertex_colors.cpp
  test_level_of_detail.cpp test_every_scale.cpp test_window.cpp)
set(SPLAT_E2E_TESTS test_cli.cpp test_bad_input.cpp test_studies.cpp test_e2e_renders.cpp test_oiio_module.cpp
  test_batch_jobs.cpp)

# The own image formats against OpenImageIO itself: the one test executable that links it (a
# program linking it pays 0.5 s at start, so every other test stays without).
set(SPLAT_OIIO_TESTS test_image_formats.cpp)

foreach(suite unit e2e oiio)
  string(TOUPPER ${suite} _list)
  add_executable(splat_${suite}_tests test_main.cpp helpers.cpp ${SPLAT_${_list}_TESTS})
  target_link_libraries(splat_${suite}_tests PRIVATE splat::splat doctest::doctest OpenEXR::OpenEXR splat_warnings)
  target_compile_definitions(splat_${suite}_tests PRIVATE SPLAT_EXE="$<TARGET_FILE:splat>"
    SPLAT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(splat_${suite}_tests splat)
  # A test that could not check what it is for on this machine says "SKIPPED:" (test::fast_build).
  doctest_discover_tests(splat_${suite}_tests PROPERTIES LABELS ${suite} SKIP_REGULAR_EXPRESSION "SKIPPED:")
endforeach()

target_link_libraries(splat_oiio_tests PRIVATE OpenImageIO::OpenImageIO)

# ctest takes a test's name as a CMake list, so a ';' in a doctest name splits it into tests whose
# filters match nothing and pass without running anything: refused here.

foreach(_source IN LISTS SPLAT_UNIT_TESTS SPLAT_E2E_TESTS SPLAT_OIIO_TESTS)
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
  foreach(_class RenderEqualsCli WarpEqualsCli TableKernels ErrorsAndApi Examples OptionParity Windows Distributed StudyPageInBrowser)
    add_test(NAME "python: ${_class}" COMMAND ${SPLAT_PYTHON_EXECUTABLE} -m unittest -v test_splat.${_class}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties("python: ${_class}" PROPERTIES LABELS python ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SPLAT_EXE=$<TARGET_FILE:splat>;SPLAT_SOURCE_DIR=${PROJECT_SOURCE_DIR}${_preload}")
  endforeach()
endif()
