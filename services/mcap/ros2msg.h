#pragma once
// The ROS 2 message definitions of idl/ros2msg/ (`pkg/msg/Type`, the field
// layout of idl/magdot.idl and idl/ros2/ in ROS 2's .msg language, names
// lower-case as ROS 2 wants them) and MCAP's ros2msg schemas of them.
#include <string>

namespace magdot::mcap {

// MCAP's `ros2msg` schema of `type` (e.g. "sensor_msgs/msg/JointState"):
// its definition, then each type it uses, once, after a line of 80 '='
// and "MSG: pkg/Type", as rosbag2 writes them. Throws Error for a type
// idl/ros2msg/ has not.
std::string ros2msg_schema(const std::string& type);

}  // namespace magdot::mcap
