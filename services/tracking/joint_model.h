#pragma once
// The joint model shared by the Cramér-Rao bound and the default tracker:
// the field of the partner's magnet at one sensor, given the pose of S2 in
// S1 (Eq. 12, and the octupole, with the magnet placed by the relative pose), with Jacobians
// with respect to a rotation increment on the right (R12 · exp([ω]×), at
// ω = 0) and the translation t12.
#include <Eigen/Core>

#include "common/geometry.h"
#include "common/rig.h"

namespace magdot::tracking {

// The partner's magnet placed in the frame of the unit that sees it, at a
// pose, with the derivatives of its position and moment by the pose: the
// part of joint_model_field that all the unit's sensors share, computed once.
struct PlacedMagnet {
  Eigen::Vector3d position_mm, moment;
  Eigen::Matrix3d position_by_rotation, moment_by_rotation, position_by_translation;
  double octupole_mm2;
};
PlacedMagnet place_partner(const Magnet& partner, double octupole_mm2, bool on_proximal, const Pose& s2_in_s1);
// joint_model_field at one sensor of the placed magnet.
Eigen::Vector3d placed_field(const PlacedMagnet& m, const Eigen::Vector3d& sensor_mm, Eigen::Matrix3d* d_rotation,
                             Eigen::Matrix3d* d_translation);

// `on_proximal`: the sensor is on unit 1 and sees magnet 2 at R p2 + t;
// otherwise it is on unit 2 and sees magnet 1 at Rᵀ (p1 − t). The magnet is
// a dipole with the octupole term `octupole_mm2` (0: the dipole alone).
Eigen::Vector3d joint_model_field(const Magnet& partner, double octupole_mm2, bool on_proximal, const Pose& s2_in_s1,
                                  const Eigen::Vector3d& sensor_mm, Eigen::Matrix3d* d_rotation,
                                  Eigen::Matrix3d* d_translation);

// The right Jacobian of SO(3): d(exp(ω + δ)) = exp(ω) [J_r(ω) δ]×.
Eigen::Matrix3d right_jacobian(const Eigen::Vector3d& w);

}  // namespace magdot::tracking
