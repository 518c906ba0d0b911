include_guard(GLOBAL)

include(CMakePackageConfigHelpers)

install(TARGETS qaview EXPORT qaviewTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/qaview DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp")
install(EXPORT qaviewTargets NAMESPACE qaview:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/qaview)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/qaviewConfig.cmake.in
  ${PROJECT_BINARY_DIR}/qaviewConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/qaview)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/qaviewConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/qaviewConfig.cmake ${PROJECT_BINARY_DIR}/qaviewConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/qaview)
