#include "ros2/robot_model.h"

#include <set>

#include "common/error.h"

namespace magdot::ros2 {
namespace {

Pose translation(const Eigen::Vector3d& t) { return {Eigen::Matrix3d::Identity(), t}; }

}  // namespace

std::string angle_name(const std::string& joint, bool phi) { return joint + (phi ? "_phi" : "_theta"); }

Pose RobotJoint::at(double angle_deg) const {
  if (!revolute) return origin;
  return origin * Pose{Eigen::AngleAxisd(deg2rad(angle_deg), axis).toRotationMatrix(), Eigen::Vector3d::Zero()};
}

std::vector<const RobotJoint*> RobotModel::moving() const {
  std::vector<const RobotJoint*> out;
  for (const auto& j : joints)
    if (j.revolute && !j.phi) {
      out.push_back(&j);
      for (const auto& k : joints)
        if (k.revolute && k.phi && k.body_joint == j.body_joint) out.push_back(&k);
    }
  return out;
}

std::map<std::string, Pose> RobotModel::link_poses(const std::map<std::string, Angles>& angles) const {
  std::map<std::string, Pose> world;
  world[links.front()] = Pose{};
  for (const auto& j : joints) {
    double a = 0;
    if (j.revolute) {
      auto it = angles.find(j.body_joint);
      if (it != angles.end()) a = j.phi ? it->second.phi_deg : it->second.theta_deg;
    }
    world[j.child] = world.at(j.parent) * j.at(a);
  }
  return world;
}

// With J the joint centre in the parent (the proximal unit's orientation),
// the kinematics give child = J · M(angles) · T(−c) · rest · child_in_distal
// (kinematics.cpp): M is the revolute chain, the rest is one fixed joint.
RobotModel robot_model(const Rig& rig, const Body& body, const std::string& name) {
  RobotModel m;
  m.name = name;
  std::set<std::string> taken;
  auto link = [&](const std::string& l, const std::string& key) {
    if (!taken.insert(l).second) fail(rig.source, 0, key, "the link name '" + l + "' is taken twice in the robot model");
    m.links.push_back(l);
  };
  for (size_t i = 0; i < body.segments.size(); ++i) {
    const BodySegment& s = body.segments[i];
    const std::string key = "body.segments[" + std::to_string(i) + "]";
    if (s.parent < 0) {
      link(s.id, key + ".id");
      continue;
    }
    const std::string& parent = body.segments[static_cast<size_t>(s.parent)].id;
    m.bones_mm[parent].push_back(s.rest_in_parent.t);
    if (s.joint.empty()) {
      link(s.id, key + ".id");
      m.joints.push_back({s.id + "_fixed", parent, s.id, false, s.rest_in_parent, Eigen::Vector3d::UnitZ(), "", false});
      continue;
    }
    const JointGeometry& g = body.geometry.at(s.joint);
    if (g.twist_deg != 0.0)
      fail(rig.source, 0, "joints." + s.joint, "a ROS 2 or URDF model needs a joint without twist");
    const Eigen::Vector3d c = g.centre();
    const Pose centre = s.proximal_in_parent * translation(c);
    const Pose rest = g.relative_pose({});
    const Pose behind = translation(-c) * rest * s.child_in_distal;
    std::string last = parent;
    if (g.dof == 2) {
      const std::string phi = angle_name(s.joint, true);
      link(phi + "_link", key + ".joint");
      m.joints.push_back({phi, parent, phi + "_link", true, centre, Eigen::Vector3d::UnitZ(), s.joint, true});
      last = phi + "_link";
    }
    const std::string theta = angle_name(s.joint, false);
    link(theta + "_link", key + ".joint");
    m.joints.push_back({theta, last, theta + "_link", true, g.dof == 2 ? Pose{} : centre,
                        g.dof == 2 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ(), s.joint, false});
    link(s.id, key + ".id");
    m.joints.push_back({s.id + "_fixed", theta + "_link", s.id, false, behind, Eigen::Vector3d::UnitZ(), "", false});
  }
  return m;
}

}  // namespace magdot::ros2
