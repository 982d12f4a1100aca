# The Debian packages splat builds on (.ci/setup installs them). splatConfig.cmake asks for the
# same ones, so the two lists are kept together in cmake/find-dependencies.cmake.
include(${CMAKE_CURRENT_LIST_DIR}/find-dependencies.cmake)
find_package(CLI11 CONFIG REQUIRED)  # the tool's command line only (splat/app)
find_package(doctest REQUIRED)       # the tests only
find_package(OpenImageIO CONFIG REQUIRED)  # the module core/io/oiio and the tests, not the libraries
find_package(assimp CONFIG REQUIRED)       # the module mesh/io/assimp only

# Debian's OpenImageIO config lists /usr/include/opencv4, which does not exist: keep existing paths only.
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
set(_oiio_inc_ok "")
foreach(_dir IN LISTS _oiio_inc)
  if(EXISTS "${_dir}")
    list(APPEND _oiio_inc_ok "${_dir}")
  endif()
endforeach()
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_inc_ok}")
