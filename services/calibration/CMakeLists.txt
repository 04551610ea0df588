# Calibration: the thermal (Sec. 3.4), bias (Sec. 3.3.1) and iron fits and the
# frame corrector; they write the calibration document of common/.
add_library(magdot_calibration STATIC
  bias_fit.cpp
  frame_corrector.cpp
  iron_calibration.cpp
  joint_fit.cpp
  thermal_fit.cpp)
target_link_libraries(magdot_calibration PUBLIC magdot_common)

# The service over DDS (node/), a thin main over it.
add_library(magdot_calibration_node STATIC node/calibration_service.cpp)
target_link_libraries(magdot_calibration_node PUBLIC magdot_calibration magdot_dds)
add_executable(magdot-calibration node/main.cpp)
target_link_libraries(magdot-calibration PRIVATE magdot_calibration_node)
