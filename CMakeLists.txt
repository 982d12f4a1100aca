cmake_minimum_required(VERSION 3.20)
project(splat VERSION 0.9.0 LANGUAGES CXX
  DESCRIPTION "texture mapping by forward splatting and backward resampling with Jacobian-scaled filters")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O3 in Release (CMake's default is -O2); no -march so the binary runs on any x86-64 machine.
string(REPLACE "-O2" "-O3" CMAKE_CXX_FLAGS_RELEASE "${CMAKE_CXX_FLAGS_RELEASE}")

# No errno from the math functions: GCC then emits sqrtsd alone, without the test and call into
# libm it keeps for a negative argument (every splat's principal footprint takes three). The
# same IEEE operations, so the same bytes; this tree's targets only, not the package's users.
add_compile_options(-fno-math-errno)

include(GNUInstallDirs)
# The libraries are static and also linked into the Python extension (a shared object).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# The project's own warnings, on every target of this tree and not passed on to consumers of the
# installed package. -Wno-restrict: GCC 12 false positives inside std::string (GCC bug 105329).
add_library(splat_warnings INTERFACE)
target_compile_options(splat_warnings INTERFACE -Wall -Wextra -Wno-deprecated-declarations
  -Wno-missing-field-initializers $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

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

include(cmake/dependencies.cmake)

# splat_add_library(NAME SOURCES...): one of the project's libraries, its headers included from
# the repository's root ("core/image/image.hpp", "splat/forward/splatter.hpp") in the build tree and
# from include/splat once installed.
function(splat_add_library name)
  add_library(${name} ${ARGN})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/splat>)
  target_link_libraries(${name} PRIVATE $<BUILD_INTERFACE:splat_warnings>)
  set_property(GLOBAL APPEND PROPERTY SPLAT_LIBRARIES ${name})
endfunction()

configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/generated/splat/version.hpp @ONLY)
configure_file(cmake/module_paths.hpp.in ${PROJECT_BINARY_DIR}/generated/splat/module_paths.hpp @ONLY)

add_subdirectory(core)
add_subdirectory(mesh)
add_subdirectory(splat)
option(SPLAT_PYTHON "build the Python module (pybind11)" ON)
if(SPLAT_PYTHON)
  add_subdirectory(splat/python)
endif()

include(CTest)
if(SPLAT_FUZZ)
  add_subdirectory(tests/fuzz)
elseif(BUILD_TESTING)
  add_subdirectory(tests)
endif()

include(cmake/install.cmake)
