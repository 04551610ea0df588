#pragma once
// A joint's angles (SPEC §2) from the pose of its distal unit in its
// proximal unit: θ for a hinge; θ and φ of the limb for a 2-DoF joint.
#include <Eigen/Core>

#include "common/geometry.h"
#include "common/rig.h"

namespace magdot {

Angles joint_angles(const Joint& joint, const Eigen::Matrix3d& R12);

}  // namespace magdot
