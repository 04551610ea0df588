#pragma once
// The joint tracker's free solve as a fixed-size problem for
// levenberg_marquardt.h: the relative pose R12, t12 and each unit's
// background, from both units' weighted readings under the joint model (the
// cost of two UnitResiduals, reading by reading the same arithmetic). Its
// information JᵀJ at the solution is the Fisher information of the twelve
// parameters in the order of AngleBound::covariance (ω, t, g1, g2).
#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "common/geometry.h"
#include "common/rig.h"
#include "tracking/unit_residual.h"
#include "tracking/weighted_reading.h"

namespace magdot::tracking {

class JointPoseProblem {
 public:
  static constexpr int kParams = 12;
  using Matrix = Eigen::Matrix<double, kParams, kParams>;
  using Vector = Eigen::Matrix<double, kParams, 1>;

  // One unit's readings and the magnet they see. All must outlive the problem.
  struct Side {
    const std::vector<WeightedReading>* readings;
    const Magnet* partner;
    double octupole_mm2;
  };

  JointPoseProblem(Side proximal, Side distal, const Pose& start, const Eigen::Vector3d& g1,
                   const Eigen::Vector3d& g2)
      : sides_{proximal, distal}, pose_(start), g_{g1, g2} {}

  double evaluate(const Vector& delta, Matrix* H, Vector* grad) const {
    const Pose pose = moved(delta);
    double sum = 0.0;
    if (H) H->setZero();
    if (grad) grad->setZero();
    Eigen::Matrix3d Jr, Jt;
    for (int k = 0; k < 2; ++k) {
      const Side& side = sides_[k];
      const int c = 6 + 3 * k;  // the column of this unit's background
      const Eigen::Vector3d g = g_[k] + delta.segment<3>(c);
      const PlacedMagnet placed = place_partner(*side.partner, side.octupole_mm2, k == 0, pose);
      // This unit's share, in fixed blocks: by the pose (A = [Jr Jt], 3 × 6)
      // and by its background, whose Jacobian is diag(1/σ).
      Eigen::Matrix<double, 6, 6> HAA = Eigen::Matrix<double, 6, 6>::Zero();
      Eigen::Matrix<double, 6, 3> HAg = Eigen::Matrix<double, 6, 3>::Zero();
      Eigen::Vector3d Hgg = Eigen::Vector3d::Zero(), gg = Eigen::Vector3d::Zero();
      Eigen::Matrix<double, 6, 1> gA = Eigen::Matrix<double, 6, 1>::Zero();
      Eigen::Matrix<double, 3, 6> A;
      for (const WeightedReading& r : *side.readings) {
        const Eigen::Vector3d res = weighted_joint_residual(r, placed, g, H ? &Jr : nullptr, H ? &Jt : nullptr);
        sum += res.squaredNorm();
        if (!H) continue;
        A.leftCols<3>() = Jr;
        A.rightCols<3>() = Jt;
        // Coefficient-wise products: at these sizes Eigen's blocked GEMM only costs.
        HAA.noalias() += A.transpose().lazyProduct(A);
        HAg.noalias() += A.transpose() * r.inv_sigma.asDiagonal();
        Hgg += r.inv_sigma.cwiseAbs2();
        gA.noalias() += A.transpose().lazyProduct(res);
        gg += r.inv_sigma.cwiseProduct(res);
      }
      if (!H) continue;
      H->topLeftCorner<6, 6>() += HAA;
      H->block<6, 3>(0, c) = HAg;
      H->block<3, 6>(c, 0) = HAg.transpose();
      H->block<3, 3>(c, c).diagonal() = Hgg;
      grad->head<6>() += gA;
      grad->segment<3>(c) = gg;
    }
    return std::isfinite(sum) ? 0.5 * sum : INFINITY;
  }

  // At the state itself.
  double linearize(Matrix& H, Vector& grad) const { return evaluate(Vector::Zero(), &H, &grad); }

  // Moved to a solution found elsewhere (the Ceres solve).
  void set_state(const Pose& pose, const Eigen::Vector3d& g1, const Eigen::Vector3d& g2) {
    pose_ = pose;
    g_[0] = g1;
    g_[1] = g2;
  }

  void step(const Vector& delta) {
    pose_ = moved(delta);
    g_[0] += delta.segment<3>(6);
    g_[1] += delta.segment<3>(9);
  }

  double norm() const { return std::sqrt(pose_.t.squaredNorm() + g_[0].squaredNorm() + g_[1].squaredNorm()); }

  const Pose& pose() const { return pose_; }
  const Eigen::Vector3d& background(int unit) const { return g_[unit]; }

 private:
  Pose moved(const Vector& delta) const {
    return {pose_.R * rot_vec(delta.head<3>()), pose_.t + delta.segment<3>(3)};
  }

  Side sides_[2];
  Pose pose_;
  Eigen::Vector3d g_[2];
};

}  // namespace magdot::tracking
