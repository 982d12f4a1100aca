# `cmake --install build --prefix P`: P/bin/splat, the libraries in P/lib, their headers under
# P/include/splat (the repository's layout, so "core/image/image.hpp" and <splat/splat.hpp> both
# resolve), and P/lib/cmake/splat/splatConfig.cmake, which gives find_package(splat) the target
# splat::splat.
include(CMakePackageConfigHelpers)
get_property(_splat_libraries GLOBAL PROPERTY SPLAT_LIBRARIES)
install(TARGETS splat RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS splat_oiio splat_assimp LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/splat)
install(TARGETS ${_splat_libraries} splat_all EXPORT splatTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(_dir core mesh splat)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${_dir} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/splat
    FILES_MATCHING PATTERN "*.hpp" PATTERN "app" EXCLUDE)
endforeach()
install(FILES ${PROJECT_BINARY_DIR}/generated/splat/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/splat/splat)
install(EXPORT splatTargets NAMESPACE splat:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/splat)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/splatConfig.cmake.in
  ${PROJECT_BINARY_DIR}/splatConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/splat)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/splatConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/splatConfig.cmake ${PROJECT_BINARY_DIR}/splatConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/find-dependencies.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/splat)
