#pragma once
// OpenSim motion (.mot, docs/formats.md): a Storage file, tab-separated,
// `inDegrees=yes`, one column per model coordinate of the mapping below.
// Joints named as config/rigs/body.yaml names them map to the coordinates
// of OpenSim's Rajagopal (2015) full-body model:
//   elbow_S -> elbow_flex_S, knee_S -> knee_angle_S: θ (flexion positive);
//   hip_S -> hip_flexion_S, hip_adduction_S, hip_rotation_S;
//   shoulder_S -> arm_flex_S, arm_add_S, arm_rot_S;
//   wrist_S -> wrist_flex_S, wrist_dev_S, and wrist_rot_S (no Rajagopal
//   coordinate: the turn a 2-DoF joint's kinematics imply);
// the three of a 2-DoF joint being the body-fixed Z-X-Y angles of the
// segment in its parent, relative to the rig's rest pose, in OpenSim's
// axes (x forward, y up, z right); on the left side (S = l) the X and Y
// angles change sign, as the model's left joints turn about −x and −y.
// Any other joint gives `<joint>_theta` (and `<joint>_phi`): SPEC §2's angles.
#include <string>
#include <vector>

#include "common/kinematics.h"
#include "common/rig.h"
#include "export/motion.h"

namespace magdot::exporting {

// The coordinate columns of `rig`'s joints, in the rig's order.
std::vector<std::string> mot_columns(const Rig& rig);
std::string mot(const Rig& rig, const Body& body, const Motion& m, const std::string& name);

}  // namespace magdot::exporting
