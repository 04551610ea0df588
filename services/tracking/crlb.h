#pragma once
// The Cramér-Rao lower bound of a joint's angles: the Fisher information of
// both units' readings about the joint's relative pose (rotation, translation)
// and a uniform background field in each unit, the magnets known (dipole and
// octupole of the rig's cylinders), under the noise model of SPEC §1. No unbiased estimator does better.
#include "common/geometry.h"
#include "common/kinematics.h"
#include "common/joint_angles.h"
#include "common/rig.h"
#include "common/sensor_model.h"

namespace magdot::tracking {

struct AngleBound {
  double sigma_theta_deg = 0.0;
  double sigma_phi_deg = 0.0;  // 2-DoF joints only
  bool observable = true;      // false when the Fisher information is singular
  // The bound's covariance of all twelve parameters: rotation increment on
  // the right of R12 (rad), translation (mm), background in S1, in S2 (µT).
  Eigen::Matrix<double, 12, 12> covariance = Eigen::Matrix<double, 12, 12>::Zero();
};

// `s2_in_s1` is the true pose of the distal unit in the proximal unit's frame.
AngleBound joint_angle_crlb(const Unit& proximal, const Unit& distal, const Joint& joint,
                            const Pose& s2_in_s1, const SensorModel& model);

// The same bound from the Fisher information of the twelve parameters at
// `s2_in_s1` (AngleBound::covariance's order): what the per-frame solve
// leaves in its JᵀJ at the estimate, so it need not be computed again.
AngleBound angle_bound(const Joint& joint, const Pose& s2_in_s1, const Eigen::Matrix<double, 12, 12>& information);

// What an estimator knows of the joint, and so the bound it can reach:
// kFree the per-frame solve above (a free relative pose, a background per
// unit: 12 parameters); kJoint the joint's kinematics (JointGeometry: the
// pose a function of the angles alone) and a background per unit;
// kJointField the kinematics and one uniform field, seen in S1 and turned
// by R12 into S2 (b2 = R12ᵀ b1), so the field's direction is one more
// measure of the angles. A ball joint's kinematics are its centre: the
// unit's turn about the limb (its twist) is a third unknown rotation.
enum class BoundModel { kFree, kJoint, kJointField };

struct JointTruth {
  const JointGeometry* geometry = nullptr;  // kJoint, kJointField
  Angles angles;                            // the bone's angles
  Eigen::Vector3d uniform_s1_uT = Eigen::Vector3d::Zero();  // kJointField: the field in S1
};

// The bound of `m`; for kFree the same as above. The covariance is that of
// the model's own parameters (angles in rad, then the backgrounds in µT).
AngleBound joint_angle_crlb(const Unit& proximal, const Unit& distal, const Joint& joint, const Pose& s2_in_s1,
                            const SensorModel& model, BoundModel m, const JointTruth& truth);

}  // namespace magdot::tracking
