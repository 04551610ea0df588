# `magdot export`: a body's motion for other tools (docs/formats.md): BVH,
# OpenSim .mot; the URDF comes from the ROS 2 robot model.
add_library(magdot_export STATIC motion.cpp bvh.cpp mot.cpp)
target_link_libraries(magdot_export PUBLIC magdot_common)
target_include_directories(magdot_export PUBLIC ${PROJECT_SOURCE_DIR}/tools)
