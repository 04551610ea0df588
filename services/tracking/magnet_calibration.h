#pragma once
// Magnet calibration: each unit's magnet as it is, not as the rig says. Real
// magnets differ from their data sheet by a few percent in moment, a degree
// or two in direction and a fraction of a millimetre in place; each unit
// then sees its partner's field off
// the model, and the two views of one relative pose disagree. Over a motion
// of the joint they can only agree with the true magnets: a bundle
// adjustment of every frame's pose and backgrounds with both magnets'
// moment vectors and centres (each in its own unit's frame), held near the
// rig's by their tolerances (kMagnet*Sigma*, common/rig.h), finds the most
// probable ones. The same frames show each sensor's own turn on its board,
// which the iron fit's sphere leaves (calibration/iron_calibration.h): a
// partner's field of some hundreds of µT, turning with the joint, where the
// iron recording has the Earth's 50 µT.
#include <Eigen/Core>
#include <optional>
#include <utility>
#include <vector>

#include "common/geometry.h"
#include "common/kinematics.h"
#include "common/rig.h"
#include "tracking/localizer.h"
#include "tracking/weighted_reading.h"

namespace magdot::tracking {

// One paired frame of the joint, and its free per-frame solve as the start.
struct PairedFrame {
  std::vector<WeightedReading> proximal, distal;
  Pose start;
  Eigen::Vector3d g1 = Eigen::Vector3d::Zero(), g2 = Eigen::Vector3d::Zero();
  double chi2_per_dof = 0.0;  // of the free solve, with the rig's magnets
  int dof = 0;
};

struct MagnetFit {
  Magnet proximal, distal;           // the units' magnets, the rig's shape and position
  double chi2_per_dof_rig = 0.0;     // the frames' χ²/dof with the rig's magnets (their free solves)
  double chi2_per_dof_fitted = 0.0;  // and with the fitted ones
  long frames = 0;
  // Each sensor's own turn (rad, by sensor number), where fitted and kept:
  // its reading b is the field turned by it (sensor_turn_residual.h).
  std::vector<Eigen::Vector3d> proximal_turns, distal_turns;
};

// A sensor's turn on its unit's board (1σ, each axis), which the iron fit
// leaves: its axes a fraction of a degree off the board's (the simulator's
// 0.3 % cross-axis error is a turn of 0.12° each way).
constexpr double kSensorTurnSigma_deg = 0.2;

// Frames beyond this many are thinned evenly: the magnets are four vectors,
// and a few hundred frames over the motion hold them many times over.
constexpr size_t kMaxMagnetFrames = 300;

// With `sensor_turns`, each sensor's own turn too, held near none by
// kSensorTurnSigma_deg.
MagnetFit fit_magnets(const Unit& proximal, const Unit& distal, const std::vector<PairedFrame>& frames,
                      FieldModel field, bool sensor_turns = false);

// The joint bundle: both magnets and the joint's kinematics `k` together,
// every frame's pose on the kinematics (its 1 or 3 rotations and the field,
// the shared one where `reference` holds the units' bias backgrounds). The
// free bundle above lets each frame's pose take up part of a magnet's error
// (six pose parameters a frame where the joint has one to three), and the
// kinematics fitted after it take up what is left (the magnets and the
// model's centres and turn are not independent on the readings): fitted in
// turn they wander along that dependence. `proximal`, `distal`: the magnets
// to start from (the free bundle's); the units' magnets are the rig's, to
// which the tolerances hold them. Each frame's `start` is its constrained
// solve's pose, `chi2_per_dof` and `dof` its χ² there: chi2_per_dof_rig of
// the result is theirs.
struct JointBundle {
  MagnetFit magnets;
  JointKinematics model;
};
JointBundle fit_joint_bundle(const Unit& u1, const Unit& u2, const Magnet& proximal, const Magnet& distal,
                             const JointKinematics& k, const std::vector<PairedFrame>& frames,
                             const std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& reference,
                             FieldModel field);

}  // namespace magdot::tracking
