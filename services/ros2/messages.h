#pragma once
// The ROS 2 messages of a skeleton (docs/ros2.md): sensor_msgs/JointState
// (radians; only the joints that have a reading), tf2_msgs/TFMessage of the
// revolute joints (the skeleton's pose: a joint without a reading at zero,
// as the body model holds it) and of the fixed ones (tf_static), in metres
// with quaternions x, y, z, w. The bridge and the MCAP recorder share them.
#include <cstdint>
#include <map>
#include <string>

#include "common/geometry.h"
#include "magdot_idl/magdot.h"
#include "ros2/robot_model.h"
#include "sensor_msgs.h"
#include "std_msgs.h"
#include "tf2_msgs.h"

namespace magdot::ros2 {

// ROS 2's names on the wire: topic "rt/<name>", types of ROS 2's -typeros2 form.
inline constexpr const char* kJointStatesTopic = "rt/joint_states";
inline constexpr const char* kTfTopic = "rt/tf";
inline constexpr const char* kTfStaticTopic = "rt/tf_static";
inline constexpr const char* kRobotDescriptionTopic = "rt/robot_description";

builtin_interfaces::msg::Time ros_time(int64_t stamp_ns);
// The joints of `s` that have a reading (finite angles).
std::map<std::string, Angles> skeleton_angles(const msg::Skeleton& s);
sensor_msgs::msg::JointState joint_state(const RobotModel& m, int64_t stamp_ns,
                                         const std::map<std::string, Angles>& angles);
tf2_msgs::msg::TFMessage moving_transforms(const RobotModel& m, int64_t stamp_ns,
                                           const std::map<std::string, Angles>& angles);
tf2_msgs::msg::TFMessage static_transforms(const RobotModel& m, int64_t stamp_ns);

}  // namespace magdot::ros2
