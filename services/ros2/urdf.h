#pragma once
// The robot model as URDF (docs/formats.md): metres and radians, the
// joints' origins as xyz and rpy (R = Rz(yaw) Ry(pitch) Rx(roll)), each
// segment drawn as cylinders to its children's origins.
#include <string>

#include "ros2/robot_model.h"

namespace magdot::ros2 {

std::string urdf(const RobotModel& m);

}  // namespace magdot::ros2
