#pragma once
// A joint's angles from its two units' calibrated readings, frame by frame.
//  - Method::kPaper: each unit localises its partner's magnet (Eq. 13); the
//    angles follow from the two views by the paper's Eq. 1–3 / 4–10.
//  - Method::kJoint (default): one solve of the relative pose (rotation,
//    translation) and both units' background fields from all twenty sensors
//    together, the magnets known from the rig: the maximum-likelihood estimate
//    of the very model behind `magdot crlb`, so it approaches that bound.
//  - With the joint's calibrated kinematics (set_kinematics), Method::kJoint
//    solves only the joint's rotation (a hinge's angle, a ball joint's
//    rotation about its centre) and the backgrounds: one uniform field for
//    both units where the bias references are set, else one per unit (the
//    bound of `magdot crlb --model joint+field` / `joint`).
#include <cstdint>
#include <array>
#include <optional>
#include <vector>

#include "common/geometry.h"
#include "common/kinematics.h"
#include "common/rig.h"
#include "tracking/crlb.h"
#include "tracking/localizer.h"

namespace magdot::tracking {

enum class Method { kPaper, kJoint };

// Quality flags of an estimate (bit set = something to look at).
enum Quality : uint32_t {
  kQualityOk = 0,
  kQualityResidual = 1u << 0,    // χ² beyond the noise model: interference or a model mismatch
  kQualitySaturated = 1u << 1,   // a sensor axis clipped at its range
  kQualityRestarted = 1u << 2,   // the track was (re)started by the global search
  kQualityInterference = 1u << 3,  // the two units see different uniform fields: a magnet nearby
};

struct JointEstimate {
  Angles angles{0, 0};
  AngleBound sigma;
  uint32_t quality = kQualityOk;
  Pose s2_in_s1;
  // The rotation whose SPEC §2 angles `angles` are: R12 of s2_in_s1, or
  // under a joint model with a skin turn the bone's (JointKinematics).
  Eigen::Matrix3d joint_R = Eigen::Matrix3d::Identity();
  std::optional<MagnetEstimate> seen_by_proximal, seen_by_distal;
  double chi2_per_dof = 0.0;
  // With background references: the uniform field seen by the proximal unit
  // less the one seen by the distal unit, turned into S1 (µT); 0 without.
  double field_mismatch_uT = 0.0;
};

class JointTracker {
 public:
  JointTracker(const Rig& rig, const Joint& joint, Method method, LocalizerOptions options = {});
  // The absolute background each unit saw at its bias recording (its frame,
  // µT), from the bias and iron calibration. With them, the two units'
  // backgrounds must be one uniform field (the Earth's), turned by R12; a
  // magnet near the joint breaks that, and is flagged kQualityInterference.
  void set_background_reference(const Eigen::Vector3d& proximal_uT, const Eigen::Vector3d& distal_uT);
  // The joint's kinematics (`magdot calibrate joint`): from now on the pose
  // is constrained to them. With the references, the uniform-field mismatch
  // is part of χ² (kQualityResidual), and field_mismatch_uT is that of the
  // units' backgrounds refitted at the constrained pose.
  void set_kinematics(const JointKinematics& k);
  // nullopt when the frame pair cannot be solved (too few usable axes).
  std::optional<JointEstimate> update(const std::vector<WeightedReading>& proximal,
                                      const std::vector<WeightedReading>& distal);

 private:
  // One joint-model solve's result.
  struct PoseSolve {
    Pose pose;
    Eigen::Vector3d g1, g2;  // the units' backgrounds
    double chi2_per_dof;
    int dof;
    Eigen::Matrix<double, 12, 12> information;  // JᵀJ at the solution
  };

  // The pose by the paper's construction from the two localisations (and,
  // for Method::kPaper, the angles).
  std::optional<Pose> initial_pose(const std::vector<WeightedReading>& proximal,
                                   const std::vector<WeightedReading>& distal, JointEstimate& e);
  // Method::kPaper: the two localisations are the estimate.
  std::optional<JointEstimate> paper_update(const std::vector<WeightedReading>& proximal,
                                            const std::vector<WeightedReading>& distal, JointEstimate& e);
  // The joint model's maximum-likelihood solve from `from` and the backgrounds g1_0, g2_0.
  std::optional<PoseSolve> solve_pose(const std::vector<WeightedReading>& proximal,
                                      const std::vector<WeightedReading>& distal, const Pose& from,
                                      const Eigen::Vector3d& g1_0, const Eigen::Vector3d& g2_0) const;
  // solve_pose from `start`, and once more from fresh localisations when the track was lost.
  std::optional<PoseSolve> solve_with_restart(const std::vector<WeightedReading>& proximal,
                                              const std::vector<WeightedReading>& distal, const Pose& start,
                                              JointEstimate& e);
  // A lost solve from a fresh start may sit in a mirror of the true pose: the
  // start turned half a turn about each axis of either unit is solved too,
  // and the best of all kept.
  std::optional<PoseSolve> escape_mirror(const std::vector<WeightedReading>& proximal,
                                         const std::vector<WeightedReading>& distal, const Pose& start,
                                         std::optional<PoseSolve> best) const;
  // The magnet a unit's sensors see, and its octupole under the field model.
  const Magnet& partner_of(bool on_proximal) const;
  double octupole_of(const Magnet& m) const;
  // The uniform-field test against the bias references: flags kQualityInterference.
  void test_uniform_field(JointEstimate& e);

  // One constrained solve's result.
  struct ConstrainedSolve {
    Pose pose;
    Eigen::Vector3d q = Eigen::Vector3d::Zero();  // the model's parameters (1 or 3)
    Eigen::Matrix3d R0 = Eigen::Matrix3d::Identity();  // a ball joint's: its bone's rotation is R0 exp([q]×)
    Eigen::Matrix3d q_covariance = Eigen::Matrix3d::Zero();
    Eigen::Vector3d field = Eigen::Vector3d::Zero();  // E in S1 (shared), else unused
    Eigen::Vector3d g1, g2;
    double chi2_per_dof;
    int dof;
  };
  std::optional<JointEstimate> constrained_update(const std::vector<WeightedReading>& proximal,
                                                  const std::vector<WeightedReading>& distal, JointEstimate& e);
  // A free start: the two localisations and the free solve from them.
  std::optional<PoseSolve> free_start(const std::vector<WeightedReading>& proximal,
                                      const std::vector<WeightedReading>& distal, JointEstimate& e);
  std::optional<ConstrainedSolve> solve_constrained(const std::vector<WeightedReading>& proximal,
                                                    const std::vector<WeightedReading>& distal, const Pose& start,
                                                    const Eigen::Vector3d& g1_0, const Eigen::Vector3d& g2_0) const;
  // Each unit's background at `pose`: the weighted mean of what the partner's
  // magnet leaves of its readings.
  Eigen::Vector3d refit_background(const std::vector<WeightedReading>& readings, bool on_proximal,
                                   const Pose& pose) const;

  const Joint& joint_;
  const Unit& u1_;
  const Unit& u2_;
  Method method_;
  LocalizerOptions options_;
  MagnetLocalizer loc1_, loc2_;  // unit 1 sees magnet 2, unit 2 sees magnet 1
  std::optional<Pose> previous_;
  Eigen::Vector3d g1_ = Eigen::Vector3d::Zero(), g2_ = Eigen::Vector3d::Zero();  // backgrounds, warm start
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> reference_;
  std::optional<JointKinematics> kinematics_;
  // Frames in the sliding sum of the uniform-field test.
  static constexpr size_t kInterferenceWindow = 16;
  std::array<double, kInterferenceWindow> window_{};  // recent test statistics, a ring
  size_t window_size_ = 0, window_next_ = 0;
  double window_sum_ = 0.0;
  SensorModel model_;
};

}  // namespace magdot::tracking
