# ROS 2: the body as a robot model (URDF) and the skeleton as ROS 2's
# messages (docs/ros2.md); `magdot export --format urdf` links the model.
add_library(magdot_ros2 STATIC robot_model.cpp urdf.cpp)
target_link_libraries(magdot_ros2 PUBLIC magdot_common)
add_library(magdot_ros2_msgs STATIC messages.cpp)
target_link_libraries(magdot_ros2_msgs PUBLIC magdot_ros2 magdot_ros2_idl magdot_idl)

# The bridge over DDS (node/), a thin main over it.
add_library(magdot_ros2_node STATIC node/ros2_bridge.cpp)
target_link_libraries(magdot_ros2_node PUBLIC magdot_ros2_msgs magdot_dds)
add_executable(magdot-ros2-bridge node/main.cpp)
target_link_libraries(magdot-ros2-bridge PRIVATE magdot_ros2_node)
