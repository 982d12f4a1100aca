# The Python module `splat` (pybind11) for the system's python3: the package build/python/splat/
# (its Python side, __init__.py, and the extension _splat), so that
# `PYTHONPATH=build/python python3 -c "import splat"` works after the build. Installed beside the
# libraries, in LIBDIR/splat/python/splat.
set(PYBIND11_FINDPYTHON ON)
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)  # Debian's, with python3-numpy (not a pyenv shim)
endif()
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(splat_python module.cpp)
target_link_libraries(splat_python PRIVATE splat_commands splat_jobs splat_warnings)
set_target_properties(splat_python PROPERTIES OUTPUT_NAME _splat
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/splat)
configure_file(splat/__init__.py ${PROJECT_BINARY_DIR}/python/splat/__init__.py COPYONLY)
configure_file(splat/distributed.py ${PROJECT_BINARY_DIR}/python/splat/distributed.py COPYONLY)
add_dependencies(splat_python splat_oiio splat_assimp)
set(SPLAT_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "the python3 the module is built for")
install(TARGETS splat_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/splat/python/splat)
install(FILES splat/__init__.py splat/distributed.py DESTINATION ${CMAKE_INSTALL_LIBDIR}/splat/python/splat)
