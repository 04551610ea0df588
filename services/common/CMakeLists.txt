# Shared by every stage: rig model, recording I/O, errors, geometry, joint and body kinematics, physics (dipole, octupole and cylinder fields), sensor model.
add_library(magdot_common STATIC
  atomic_file.cpp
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
  rig.cpp)
target_include_directories(magdot_common PUBLIC ${PROJECT_SOURCE_DIR}/services)
target_link_libraries(magdot_common PUBLIC Eigen3::Eigen yaml-cpp)
