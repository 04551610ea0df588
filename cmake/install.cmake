# What `cmake --install` puts where (GNUInstallDirs), in two components that
# are also the two .deb packages (cmake/package.cmake): runtime (the
# programs and their data), dev (the subscriber SDK) and tracking-dev (the
# tracking library). find_package(magdot) gives magdot::types and
# magdot::client (pkg-config's `magdot` the same); its component tracking
# gives magdot::tracking and magdot::common.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS magdot magdot-acquisition magdot-calibration magdot-tracking magdot-body-model magdot-ros2-bridge
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/config/rigs ${PROJECT_SOURCE_DIR}/config/scenarios
        DESTINATION ${CMAKE_INSTALL_DATADIR}/magdot COMPONENT runtime)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/deploy/profiles DESTINATION ${CMAKE_INSTALL_DATADIR}/magdot COMPONENT runtime)

install(TARGETS magdot_idl magdot_client EXPORT magdotTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/sdk/include/magdot DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
install(DIRECTORY ${PROJECT_BINARY_DIR}/idl/generated/magdot_idl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        COMPONENT dev FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_SOURCE_DIR}/idl/magdot.idl DESTINATION ${CMAKE_INSTALL_DATADIR}/magdot/idl COMPONENT dev)

set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/magdot)
install(EXPORT magdotTargets NAMESPACE magdot:: DESTINATION ${config_dir} COMPONENT dev)

# The tracking library for programs of their own (find_package(magdot
# COMPONENTS tracking)): magdot::tracking over magdot::common, their headers
# under include/magdot/ as the tree has them (common/rig.h, tracking/crlb.h).
install(TARGETS magdot_common magdot_tracking EXPORT magdotTrackingTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT tracking-dev)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/services/common ${PROJECT_SOURCE_DIR}/services/tracking
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/magdot COMPONENT tracking-dev
        FILES_MATCHING PATTERN "*.h" PATTERN "node" EXCLUDE)
install(FILES ${PROJECT_BINARY_DIR}/services/common/build_info.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/magdot/common COMPONENT tracking-dev)
install(EXPORT magdotTrackingTargets NAMESPACE magdot:: DESTINATION ${config_dir} COMPONENT tracking-dev)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/magdotConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/magdotConfig.cmake INSTALL_DESTINATION ${config_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/magdotConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/magdotConfig.cmake ${PROJECT_BINARY_DIR}/magdotConfigVersion.cmake
        DESTINATION ${config_dir} COMPONENT dev)

# The .pc file finds its prefix from where it lies, so the same file serves
# a staging prefix, /usr/local and the .deb's /usr.
set(pc_dir ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
file(RELATIVE_PATH MAGDOT_PC_TO_PREFIX /prefix/${pc_dir} /prefix)
configure_file(${PROJECT_SOURCE_DIR}/cmake/magdot.pc.in ${PROJECT_BINARY_DIR}/magdot.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/magdot.pc DESTINATION ${pc_dir} COMPONENT dev)
