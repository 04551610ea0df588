# `cpack` (or `cmake --build build --target package`): two Debian packages
# from the install components. magdot holds the services, the magdot tool
# and their data, its dependencies found by dpkg-shlibdeps from what the
# programs link; magdot-dev holds the subscriber SDK and depends on the Fast
# DDS headers it includes. tests/integration/package_test.cpp installs both
# into a fresh Debian 12 and runs lintian on them.
set(MAGDOT_MAINTAINER "MagDot developers <maintainers@magdot.org>" CACHE STRING
    "The Maintainer field of the .deb packages")

# Each package's /usr/share/doc: the copyright (DEP-5) and the changelog,
# compressed as Debian policy asks (gzip -9n: no name, no time stamp).
set(doc_dir ${PROJECT_BINARY_DIR}/debian)
configure_file(${PROJECT_SOURCE_DIR}/cmake/debian/changelog.in ${doc_dir}/changelog @ONLY)
add_custom_command(OUTPUT ${doc_dir}/changelog.gz
                   COMMAND gzip -9nf -k ${doc_dir}/changelog
                   DEPENDS ${doc_dir}/changelog VERBATIM)
add_custom_target(magdot_debian_docs ALL DEPENDS ${doc_dir}/changelog.gz)
foreach(component runtime dev tracking-dev)
  set(package magdot)
  if(NOT component STREQUAL runtime)
    set(package magdot-${component})
  endif()
  install(FILES ${PROJECT_SOURCE_DIR}/cmake/debian/copyright ${doc_dir}/changelog.gz
          DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/${package} COMPONENT ${component})
endforeach()

# cpack packs what the build made; it does not build (a test runs it in a
# built tree, and a build of its own would race the tree's).
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY TRUE)
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME magdot)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "${MAGDOT_MAINTAINER}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR}/packages)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev tracking-dev)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${MAGDOT_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
set(CPACK_INSTALL_DEFAULT_DIRECTORY_PERMISSIONS
    OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME magdot)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SECTION science)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
# `magdot plot` runs gnuplot; the URDF is checked with check_urdf.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "gnuplot-nox")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SUGGESTS "liburdfdom-tools")
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION
    "drift-free joint-angle tracking with magnets
MagDot tracks the angles of body joints from two small units on either
side of each joint, each with ten magnetometers and one magnet. This
package holds the four DDS services (acquisition, calibration, tracking,
body model) and the ROS 2 bridge, the magdot command-line tool (simulate,
calibrate, replay, eval, crlb, echo, export, plot, view), the viewer's
page, and the rigs, scenarios and deployment profiles they read.")

set(CPACK_DEBIAN_DEV_PACKAGE_NAME magdot-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "libfastrtps-dev (>= 2.9), libfastcdr-dev")
set(CPACK_DEBIAN_DEV_PACKAGE_RECOMMENDS "magdot (= ${PROJECT_VERSION})")
set(CPACK_COMPONENT_DEV_DESCRIPTION
    "drift-free joint-angle tracking with magnets - subscriber SDK
The headers, IDL, static libraries, CMake package (find_package(magdot))
and pkg-config file for programs that read MagDot's DDS topics: the IDL
types of every topic and their type supports (magdot::types), and the
topics' names, QoS and a typed subscription (magdot::client).")

set(CPACK_DEBIAN_TRACKING-DEV_PACKAGE_NAME magdot-tracking-dev)
set(CPACK_DEBIAN_TRACKING-DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_TRACKING-DEV_PACKAGE_DEPENDS
    "magdot-dev (= ${PROJECT_VERSION}), libceres-dev (>= 2.1), libyaml-cpp-dev (>= 0.7), libeigen3-dev (>= 3.4)")
set(CPACK_COMPONENT_TRACKING-DEV_DESCRIPTION
    "drift-free joint-angle tracking with magnets - tracking library
The headers, static libraries and CMake targets (find_package(magdot
COMPONENTS tracking)) of MagDot's tracking: the magnet localiser, the joint
solver, the paper's angle formulas and the Cramér-Rao bound of the angles
(magdot::tracking), over the rig model, recordings, geometry and magnet
field physics (magdot::common).")

include(CPack)
