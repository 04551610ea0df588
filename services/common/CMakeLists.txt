# Shared by every stage: rig model, the calibration document, recording I/O, errors, geometry, joint and body kinematics, physics (dipole, octupole and cylinder fields), sensor model.
add_library(magdot_common STATIC
  atomic_file.cpp
  calibration_file.cpp
  csv.cpp
  error.cpp
  geometry.cpp
  joint_angles.cpp
  kinematics.cpp
  physics/cylinder_field.cpp
  physics/dipole_field.cpp
  physics/elliptic.cpp
  physics/multipole_field.cpp
  recording.cpp
  recording_info.cpp
  results_csv.cpp
  rig.cpp
  sequence_gaps.cpp)
# The IDL's bounds, read from it so that every check against them has one source.
foreach(bound MAX_ID_LENGTH MAX_SENSORS)
  file(STRINGS ${PROJECT_SOURCE_DIR}/idl/magdot.idl line REGEX "const unsigned long ${bound} = [0-9]+")
  string(REGEX MATCH "${bound} = ([0-9]+)" _ "${line}")
  if(NOT CMAKE_MATCH_1)
    message(FATAL_ERROR "idl/magdot.idl: no constant ${bound}")
  endif()
  set(MAGDOT_${bound} ${CMAKE_MATCH_1})
endforeach()
configure_file(build_info.h.in ${PROJECT_BINARY_DIR}/services/common/build_info.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/idl/magdot.idl)
target_include_directories(magdot_common PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/services> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/services>
  $<INSTALL_INTERFACE:include/magdot>)
set_target_properties(magdot_common PROPERTIES EXPORT_NAME common)
add_library(magdot::common ALIAS magdot_common)
target_link_libraries(magdot_common PUBLIC Eigen3::Eigen yaml-cpp)
