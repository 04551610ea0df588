# Tracking: magnet localisation, joint angles, and their bounds.
add_library(magdot_tracking STATIC
  crlb.cpp
  evaluation.cpp
  joint_model.cpp
  joint_tracker.cpp
  localizer.cpp
  magnet_calibration.cpp
  motion_filter.cpp
  paper_angles.cpp
  placement.cpp)
target_link_libraries(magdot_tracking PUBLIC magdot_common Ceres::ceres)
set_target_properties(magdot_tracking PROPERTIES EXPORT_NAME tracking)
add_library(magdot::tracking ALIAS magdot_tracking)

# The service over DDS (node/) runs the offline pipeline's TrackingStage, so
# live and offline give the same numbers; a thin main over it.
add_library(magdot_tracking_node STATIC node/tracking_msgs.cpp node/tracking_service.cpp)
target_link_libraries(magdot_tracking_node PUBLIC magdot_pipeline magdot_dds)
add_executable(magdot-tracking node/main.cpp)
target_link_libraries(magdot-tracking PRIVATE magdot_tracking_node magdot_cli)
