# The offline chain of the stages (calibration → tracking) shared by the
# magdot tool, the demo and the accuracy tests; the stages themselves stay
# independent of each other.
add_library(magdot_pipeline STATIC pipeline.cpp time_order.cpp batch_tracking.cpp joint_refinement.cpp)
find_package(Threads REQUIRED)
target_link_libraries(magdot_pipeline PUBLIC magdot_calibration magdot_tracking Threads::Threads)
