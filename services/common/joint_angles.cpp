#include "common/joint_angles.h"

#include "common/geometry.h"

namespace magdot {

Angles joint_angles(const Joint& joint, const Eigen::Matrix3d& R12) {
  if (joint.dof == 1) return {hinge_angle_deg(R12), 0.0};
  const Angles b = ball_angles_deg(R12 * *joint.limb_axis_in_distal);
  return {b.theta_deg, b.phi_deg};
}

}  // namespace magdot
