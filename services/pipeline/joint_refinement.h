#pragma once
// A joint's kinematics refined on the readings themselves. `calibrate
// joint` fits them to the free per-frame solve's poses (calibration/
// joint_fit.h), and those poses carry the free solve's own small biases: on
// the knee gait its axis came 0.6° off (4σ of its scatter) and its centre
// 0.55 mm, which left the joint model's angle bent by up to 1.2°. Here the
// model moves, from the poses' fit, to where the joint model's χ² over the
// same frames is least (the constrained solve of every frame at each
// candidate: the profile likelihood of the kinematics), by Nelder–Mead. A
// hinge's parameters: the axis in both frames and the point on it in both
// frames, across the axis. A ball joint's: the centre in both frames and,
// where the model holds one, its skin turn across the limb.
#include <utility>
#include <vector>

#include "common/kinematics.h"
#include "common/rig.h"
#include "tracking/joint_tracker.h"
#include "tracking/weighted_reading.h"

namespace magdot::pipeline {

// One frame pair of the joint: the proximal and the distal unit's readings.
using ReadingPair = std::pair<std::vector<tracking::WeightedReading>, std::vector<tracking::WeightedReading>>;

struct JointRefinement {
  JointKinematics model;
  double chi2_before = 0.0, chi2_after = 0.0;  // the frames' Σ χ²/dof under the poses' fit and the refined one
  int evaluations = 0;
};

// `rig` with the magnets the tracker uses; `reference`: the units' bias
// backgrounds, when the calibration holds them (the shared field).
JointRefinement refine_joint(const Rig& rig, const Joint& joint, const JointKinematics& start,
                             const std::vector<ReadingPair>& frames,
                             const std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& reference);

}  // namespace magdot::pipeline
