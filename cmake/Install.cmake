include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS cgc EXPORT cgcTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/cgc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT cgcTargets NAMESPACE cgc:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cgc)

configure_package_config_file(cmake/cgcConfig.cmake.in
  ${PROJECT_BINARY_DIR}/cgcConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cgc)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cgcConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cgcConfig.cmake ${PROJECT_BINARY_DIR}/cgcConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cgc)
