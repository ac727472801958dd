# `cmake --install` exports rectatlas::rectatlas (and its layers, rectatlas::mesh ...) so another
# project can find_package(rectatlas).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS rectatlas ${RECTATLAS_LAYER_TARGETS} EXPORT rectatlasTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS rectatlas_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/rectatlas
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/include/rectatlas/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rectatlas)
install(EXPORT rectatlasTargets NAMESPACE rectatlas::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rectatlas)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/rectatlasConfig.cmake.in
  ${PROJECT_BINARY_DIR}/rectatlasConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rectatlas)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rectatlasConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/rectatlasConfig.cmake
              ${PROJECT_BINARY_DIR}/rectatlasConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rectatlas)
