#pragma once
// Joint calibration (`magdot calibrate joint`): a joint's kinematics from the
// relative poses solved through a short free motion of it, by the functional
// methods of optical motion capture. For a ball joint SCoRE: the one point
// fixed in both units' frames, c1 − R_i c2 = t_i in every frame, solved by
// weighted least squares. For a hinge SARA: the relative rotations share one
// axis (the principal direction of their rotation vectors), and the points
// fixed in both frames are a line along it; the one nearest the rig's
// nominal centre is kept. Each frame is weighted by its pose's covariance.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/kinematics.h"
#include "common/rig.h"

namespace magdot::calibration {

struct PoseSample {
  double t_s = 0;
  Pose s2_in_s1;
  // Of the rotation (a right increment, rad) and the translation (mm).
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
};

// The least motion that excites a model: a hinge must turn through this
// range, a ball joint this much (RMS) about its second axis of motion (a
// shoulder raised in one plane shows 2.4-3.5° there, the free solve's noise
// and the twist; shoulder_random's whole session 7.9°).
constexpr double kMinHingeRange_deg = 20.0;
constexpr double kMinBallSpread_deg = 5.0;
constexpr long kMinJointFrames = 50;
// A hinge's skin turn (JointKinematics::skin_turn) is fitted where it turned
// through this much, and kept where it is this many σ from 0.
constexpr double kMinSkinTurnRange_deg = 100.0;
constexpr double kSkinTurnSignificance = 5.0;
// A ball joint's is kept where it is this many σ from 0: without skin
// deformation the free solve's own biases reach 4σ (the shoulder's random
// motions), with it the shoulder's turn of 0.1 is 14-17σ.
constexpr double kBallSkinTurnSignificance = 8.0;

struct JointFit {
  JointKinematics model;
  // How far the model lies from the rig's nominal placement (SPEC §2): the
  // hinge axis's angle to z of S1 (0 for a ball joint), and the distance of
  // the nominal centre from the fitted axis (hinge) or centre (ball).
  double axis_off_deg = 0.0, centre_off_mm = 0.0;
  // The motion's range: a hinge's turn (deg); a ball joint's RMS turn about
  // its first and second axes (deg).
  double range_deg = 0.0, second_range_deg = 0.0;
  // The skin turn as fitted (a ball joint's: its size) and its σ (0, 0
  // when not fitted); the model keeps it where it is significant.
  double skin_turn = 0.0, sigma_skin_turn = 0.0;
  // A model refined on the readings (pipeline/joint_refinement.h): the
  // window's Σ χ²/dof under the poses' fit and under the refined model.
  std::optional<std::pair<double, double>> refined_chi2;
};

// axis_off_deg and centre_off_mm of `fit` from its model and the nominal.
void place_against_nominal(JointFit& fit, const JointGeometry& nominal);

// Throws Error naming `source` and the joint when fewer than
// kMinJointFrames frames were solved in the window.
void check_joint_frames(const Joint& joint, size_t frames, const std::string& source);

// Throws Error naming `source` and the joint when the motion does not
// excite the model, or there are too few frames.
JointFit fit_joint_kinematics(const Joint& joint, const JointGeometry& nominal, const std::vector<PoseSample>& poses,
                              const std::string& source);
std::string describe(const Joint& joint, const JointFit& fit);

}  // namespace magdot::calibration
