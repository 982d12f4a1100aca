# A project that uses an installed splat: find_package(splat), link splat::splat.
#   cmake --install build --prefix /tmp/splat-prefix
#   cmake -S examples/consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=/tmp/splat-prefix
#   cmake --build /tmp/consumer && /tmp/consumer/consumer scenes/torus-checker.json out.png
cmake_minimum_required(VERSION 3.20)
project(splat_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(splat 0.9 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE splat::splat)
