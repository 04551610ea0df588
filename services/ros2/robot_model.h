#pragma once
// The body as ROS 2 and URDF see it (docs/ros2.md): links and joints whose
// transforms, composed from the root, give every segment the pose the body
// model gives it. A hinge is one revolute joint `<joint>_theta` about z of
// its proximal unit, through the hinge axis; a 2-DoF joint two, in the
// order of SPEC §2's v(S1) = Rz(φ) Ry(θ) z: `<joint>_phi` about z, then
// `<joint>_theta` about the turned y, through the joint centre. Fixed
// joints carry the rest: the rigid links and each segment's place behind
// its joint. Lengths in mm here; the ROS messages and URDF take metres.
#include <map>
#include <string>
#include <vector>

#include "common/geometry.h"
#include "common/kinematics.h"
#include "common/rig.h"

namespace magdot::ros2 {

struct RobotJoint {
  std::string name, parent, child;  // the joint and its two links
  bool revolute = false;
  Pose origin;                                          // the child at zero, in the parent
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();      // revolute: in the child frame
  std::string body_joint;                               // revolute: the MagDot joint that moves it
  bool phi = false;                                     // revolute: driven by φ (else θ)

  // The child's pose in the parent with the joint at `angle_deg`.
  Pose at(double angle_deg) const;
};

struct RobotModel {
  std::string name;                  // the robot's name (URDF)
  std::vector<std::string> links;    // the root first
  std::vector<RobotJoint> joints;    // parents before children
  // Per segment link with children: the children's origins at rest, in it
  // (mm), drawn as the bones of the URDF.
  std::map<std::string, std::vector<Eigen::Vector3d>> bones_mm;

  // The revolute joints, in the order of joint_states: the joints in the
  // order of the body's segments, θ before φ.
  std::vector<const RobotJoint*> moving() const;
  // Every link's pose in the root for the MagDot joints' angles (a joint
  // not in `angles` at its zero pose).
  std::map<std::string, Pose> link_poses(const std::map<std::string, Angles>& angles) const;
};

// Throws Error naming the rig's key when the body cannot be written as
// revolute joints (a 2-DoF joint with a twist) or a link's name is taken
// twice. A distal unit turned on its segment (limb axis off z) is the
// unturned one behind a fixed rotation (kinematics.h), so it can.
RobotModel robot_model(const Rig& rig, const Body& body, const std::string& name);

// The joint-state name of one angle of a joint.
std::string angle_name(const std::string& joint, bool phi);

}  // namespace magdot::ros2
