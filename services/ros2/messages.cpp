#include "ros2/messages.h"

#include <cmath>

namespace magdot::ros2 {
namespace {

geometry_msgs::msg::TransformStamped transform(const RobotJoint& j, int64_t stamp_ns, const Pose& p) {
  geometry_msgs::msg::TransformStamped t;
  t.header().stamp(ros_time(stamp_ns));
  t.header().frame_id(j.parent);
  t.child_frame_id(j.child);
  t.transform().translation().x(p.t.x() * 1e-3);
  t.transform().translation().y(p.t.y() * 1e-3);
  t.transform().translation().z(p.t.z() * 1e-3);
  const Eigen::Quaterniond q(p.R);
  t.transform().rotation().x(q.x());
  t.transform().rotation().y(q.y());
  t.transform().rotation().z(q.z());
  t.transform().rotation().w(q.w());
  return t;
}

}  // namespace

builtin_interfaces::msg::Time ros_time(int64_t stamp_ns) {
  builtin_interfaces::msg::Time t;
  int64_t sec = stamp_ns / 1'000'000'000, ns = stamp_ns % 1'000'000'000;
  if (ns < 0) ns += 1'000'000'000, --sec;
  t.sec(static_cast<int32_t>(sec));
  t.nanosec(static_cast<uint32_t>(ns));
  return t;
}

std::map<std::string, Angles> skeleton_angles(const msg::Skeleton& s) {
  std::map<std::string, Angles> out;
  for (const auto& j : s.joints()) {
    if (!std::isfinite(j.theta_deg())) continue;
    out[j.joint().to_string()] = {j.theta_deg(), j.dof() == 2 && std::isfinite(j.phi_deg()) ? j.phi_deg() : 0.0};
  }
  return out;
}

sensor_msgs::msg::JointState joint_state(const RobotModel& m, int64_t stamp_ns,
                                         const std::map<std::string, Angles>& angles) {
  sensor_msgs::msg::JointState js;
  js.header().stamp(ros_time(stamp_ns));
  for (const RobotJoint* j : m.moving()) {
    auto it = angles.find(j->body_joint);
    if (it == angles.end()) continue;
    js.name().push_back(j->name);
    js.position().push_back(deg2rad(j->phi ? it->second.phi_deg : it->second.theta_deg));
  }
  return js;
}

tf2_msgs::msg::TFMessage moving_transforms(const RobotModel& m, int64_t stamp_ns,
                                           const std::map<std::string, Angles>& angles) {
  tf2_msgs::msg::TFMessage tf;
  for (const auto& j : m.joints) {
    if (!j.revolute) continue;
    auto it = angles.find(j.body_joint);
    const double a = it == angles.end() ? 0.0 : j.phi ? it->second.phi_deg : it->second.theta_deg;
    tf.transforms().push_back(transform(j, stamp_ns, j.at(a)));
  }
  return tf;
}

tf2_msgs::msg::TFMessage static_transforms(const RobotModel& m, int64_t stamp_ns) {
  tf2_msgs::msg::TFMessage tf;
  for (const auto& j : m.joints)
    if (!j.revolute) tf.transforms().push_back(transform(j, stamp_ns, j.origin));
  return tf;
}

}  // namespace magdot::ros2
