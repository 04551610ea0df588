# Calibration: thermal (Sec. 3.4), bias (Sec. 3.3.1), iron; the calibration file.
add_library(magdot_calibration STATIC
  calibration_file.cpp
  iron_calibration.cpp
  thermal_calibration.cpp)
target_link_libraries(magdot_calibration PUBLIC magdot_common)

add_executable(magdot-calibration main.cpp)
target_link_libraries(magdot-calibration PRIVATE magdot_calibration magdot_dds)
