# Tracking: magnet localisation, joint angles, and their bounds.
add_library(magdot_tracking STATIC
  crlb.cpp
  evaluation.cpp
  joint_model.cpp
  joint_tracker.cpp
  localizer.cpp
  paper_angles.cpp)
target_link_libraries(magdot_tracking PUBLIC magdot_common Ceres::ceres)

# The service links the offline pipeline's TrackingStage, so live and
# offline give the same numbers.
add_executable(magdot-tracking main.cpp)
target_link_libraries(magdot-tracking PRIVATE magdot_pipeline magdot_dds)
