add_executable(magdot
  calibrate_verb.cpp
  crlb_verb.cpp
  echo_mcap.cpp
  echo_verb.cpp
  export_verb.cpp
  health_verb.cpp
  main.cpp
  plot_verb.cpp
  progress.cpp
  record_verb.cpp
  recording_verb.cpp
  rig_verb.cpp
  security_verb.cpp
  simulate_verb.cpp
  track_verbs.cpp
  view_verb.cpp)
target_link_libraries(magdot PRIVATE magdot_acquisition magdot_acquisition_serial magdot_pipeline magdot_calibration magdot_tracking magdot_common magdot_dds magdot_cli magdot_export magdot_plot magdot_view magdot_ros2_msgs CLI11::CLI11)
