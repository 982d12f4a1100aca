cmake_minimum_required(VERSION 3.20)
project(splat LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O3 in Release; no -march so the binary runs on any x86-64 machine CI may get.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
# -Wno-restrict: GCC 12 false positives inside std::string (GCC bug 105329).
add_compile_options(-Wall -Wextra -Wno-deprecated-declarations -Wno-missing-field-initializers)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)
endif()

# AddressSanitizer + UndefinedBehaviorSanitizer build of everything (.ci/sanitize): every
# finding is fatal, so a test that trips one fails.
option(SPLAT_SANITIZE "build with -fsanitize=address,undefined" OFF)
if(SPLAT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# libFuzzer targets (.ci/fuzz; clang only): everything instrumented for coverage, ASan and UBSan.
option(SPLAT_FUZZ "build the libFuzzer targets of tests/fuzz (needs clang)" OFF)
if(SPLAT_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenImageIO CONFIG REQUIRED)
find_package(OpenMesh CONFIG REQUIRED)
find_package(TBB REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(doctest REQUIRED)

# Debian's OpenImageIO config lists /usr/include/opencv4, which does not exist: keep existing paths only.
get_target_property(_oiio_inc OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
set(_oiio_inc_ok "")
foreach(_dir IN LISTS _oiio_inc)
  if(EXISTS "${_dir}")
    list(APPEND _oiio_inc_ok "${_dir}")
  endif()
endforeach()
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_inc_ok}")

add_subdirectory(core)
add_subdirectory(mesh)
add_subdirectory(splat)

include(CTest)
if(SPLAT_FUZZ)
  add_subdirectory(tests/fuzz)
elseif(BUILD_TESTING)
  add_subdirectory(tests)
endif()
