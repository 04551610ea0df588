#pragma once
// The constrained solve (JointTracker with the joint's kinematics) for the
// fixed-size Levenberg–Marquardt (levenberg_marquardt.h): the joint's
// parameters (kJoint: 1 for a hinge, 3 for a ball joint) and the field (3:
// one uniform field E in S1 shared by both units; 6: each unit's own
// background), each reading's residual and derivatives those of
// ConstrainedUnitResidual (constrained_residual.h), its partner magnet placed
// once per unit and evaluation.
#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "common/kinematics.h"
#include "tracking/constrained_residual.h"

namespace magdot::tracking {

// One unit's readings, the magnet they see and how its background enters.
// The readings and the magnet must outlive the problem.
struct ConstrainedSide {
  const std::vector<WeightedReading>* readings;
  const Magnet* partner;
  double octupole_mm2;
  BackgroundModel background;
};

template <int kJoint, bool kShared>
class ConstrainedPoseProblem {
 public:
  static constexpr int kFields = kShared ? 1 : 2;
  static constexpr int kParams = kJoint + 3 * kFields;
  using Matrix = Eigen::Matrix<double, kParams, kParams>;
  using Vector = Eigen::Matrix<double, kParams, 1>;
  using Joint = Eigen::Matrix<double, kJoint, 1>;
  using Side = ConstrainedSide;

  // `f2` is unused with a shared field (f1 is E then).
  ConstrainedPoseProblem(Side proximal, Side distal, const JointKinematics& model, const Eigen::Matrix3d& R0,
                         const Joint& q, const Eigen::Vector3d& f1, const Eigen::Vector3d& f2)
      : sides_{proximal, distal}, model_(&model), R0_(R0), q_(q), f_{f1, f2} {}

  // ½ Σ r² at the state moved by `delta`, and there (unless null) JᵀJ and Jᵀr.
  double evaluate(const Vector& delta, Matrix* H, Vector* grad) const {
    const Joint q = q_ + delta.template head<kJoint>();
    const bool jac = H || grad;
    ParameterJacobian dR(3, kJoint), dt(3, kJoint), jq(3, kJoint);
    const Pose pose = constrained_pose(*model_, R0_, q.data(), jac ? &dR : nullptr, jac ? &dt : nullptr);
    if (H) H->setZero();
    if (grad) grad->setZero();
    Eigen::Matrix<double, 3, kParams> J = Eigen::Matrix<double, 3, kParams>::Zero();
    Eigen::Matrix3d jf;
    double cost = 0.0;
    for (int s = 0; s < 2; ++s) {
      const Side& side = sides_[s];
      const int f = kShared ? 0 : s;
      const int at = kJoint + 3 * f;  // the field's parameters
      const Eigen::Vector3d field = f_[f] + delta.template segment<3>(at);
      const SideBackground bg = side_background(side.background, s == 0, pose, field);
      const PlacedMagnet placed = place_partner(*side.partner, side.octupole_mm2, s == 0, pose);
      J.template rightCols<3 * kFields>().setZero();  // the other unit's field, when each has its own
      for (const WeightedReading& r : *side.readings) {
        const Eigen::Vector3d res =
            constrained_reading_residual(placed, r, bg, dR, dt, jac ? &jq : nullptr, jac ? &jf : nullptr);
        cost += 0.5 * res.squaredNorm();
        if (!jac) continue;
        J.template leftCols<kJoint>() = jq;
        J.template block<3, 3>(0, at) = jf;
        if (H) H->noalias() += J.transpose() * J;
        if (grad) grad->noalias() += J.transpose() * res;
      }
    }
    return cost;
  }

  double linearize(Matrix& H, Vector& grad) const { return evaluate(Vector::Zero(), &H, &grad); }

  void step(const Vector& delta) {
    q_ += delta.template head<kJoint>();
    for (int f = 0; f < kFields; ++f) f_[f] += delta.template segment<3>(kJoint + 3 * f);
  }

  double norm() const {
    double n2 = q_.squaredNorm();
    for (int f = 0; f < kFields; ++f) n2 += f_[f].squaredNorm();
    return std::sqrt(n2);
  }

  const Joint& joint() const { return q_; }
  const Eigen::Vector3d& field(int f) const { return f_[f]; }

 private:
  Side sides_[2];
  const JointKinematics* model_;
  Eigen::Matrix3d R0_;
  Joint q_;
  Eigen::Vector3d f_[2];
};

}  // namespace magdot::tracking
