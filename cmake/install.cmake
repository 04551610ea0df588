# What `cmake --install` puts where (GNUInstallDirs), and the package other
# projects find: find_package(magdot) gives magdot::types and
# magdot::client; pkg-config's `magdot` the same.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS magdot magdot-acquisition magdot-calibration magdot-tracking magdot-body-model
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS magdot_idl magdot_client EXPORT magdotTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/sdk/include/magdot DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_BINARY_DIR}/idl/generated/magdot_idl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_SOURCE_DIR}/idl/magdot.idl DESTINATION ${CMAKE_INSTALL_DATADIR}/magdot/idl)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/rigs ${PROJECT_SOURCE_DIR}/config/scenarios
        DESTINATION ${CMAKE_INSTALL_DATADIR}/magdot)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/profiles DESTINATION ${CMAKE_INSTALL_DATADIR}/magdot)

set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/magdot)
install(EXPORT magdotTargets NAMESPACE magdot:: DESTINATION ${config_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/magdotConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/magdotConfig.cmake INSTALL_DESTINATION ${config_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/magdotConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/magdotConfig.cmake ${PROJECT_BINARY_DIR}/magdotConfigVersion.cmake
        DESTINATION ${config_dir})

configure_file(${PROJECT_SOURCE_DIR}/cmake/magdot.pc.in ${PROJECT_BINARY_DIR}/magdot.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/magdot.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
