#pragma once
// The joint tracker's cost function: all sensors of one unit under the joint
// model (joint_model.h), each weighted by 1/σ. The rotation is a right
// increment ω on the solve's start R0, so the analytic Jacobians of
// joint_model_field apply through the right Jacobian of SO(3); one block per
// unit computes the pose once per evaluation
// (tests/tracking/unit_residual_test.cpp checks them with Ceres'
// GradientChecker).
#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <vector>

#include "common/geometry.h"
#include "common/rig.h"
#include "tracking/joint_model.h"
#include "tracking/weighted_reading.h"

namespace magdot::tracking {

// One reading's weighted residual (b + g − B) / σ under the joint model, the
// partner's magnet placed (place_partner), and its weighted Jacobians by a
// right increment of R12 (at ω = 0) and by t12: the arithmetic of this cost
// function and of the fixed-size solve (joint_pose_problem.h).
inline Eigen::Vector3d weighted_joint_residual(const WeightedReading& r, const PlacedMagnet& partner,
                                               const Eigen::Vector3d& g, Eigen::Matrix3d* d_rotation,
                                               Eigen::Matrix3d* d_translation) {
  const Eigen::Vector3d b = placed_field(partner, r.sensor_mm, d_rotation, d_translation);
  if (d_rotation) *d_rotation = r.inv_sigma.asDiagonal() * *d_rotation;
  if (d_translation) *d_translation = r.inv_sigma.asDiagonal() * *d_translation;
  return (b + g - r.b_uT).cwiseProduct(r.inv_sigma);
}

// Parameters: ω (rad, the rotation R0 · exp([ω]×) of S2 in S1), t12 (mm)
// and the unit's background field (µT). `readings` and `partner` must
// outlive the residual.
class UnitResidual : public ceres::CostFunction {
 public:
  UnitResidual(const std::vector<WeightedReading>& readings, const Magnet& partner, double octupole_mm2,
               bool on_proximal, const Eigen::Matrix3d& R0)
      : readings_(readings), partner_(partner), octupole_(octupole_mm2), on_proximal_(on_proximal), R0_(R0) {
    set_num_residuals(3 * static_cast<int>(readings.size()));
    *mutable_parameter_block_sizes() = {3, 3, 3};  // ω, t, background
  }

  bool Evaluate(double const* const* x, double* residuals, double** jac) const override {
    const Eigen::Map<const Eigen::Vector3d> w(x[0]), t(x[1]), g(x[2]);
    const Pose pose{R0_ * rot_vec(w), t};
    const Eigen::Matrix3d Jw = jac && jac[0] ? right_jacobian(w) : Eigen::Matrix3d::Identity();
    using RowMajor = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
    Eigen::Matrix3d Jr, Jt;
    const PlacedMagnet placed = place_partner(partner_, octupole_, on_proximal_, pose);
    for (size_t i = 0; i < readings_.size(); ++i) {
      const WeightedReading& r = readings_[i];
      Eigen::Map<Eigen::Vector3d>{residuals + 3 * i} =
          weighted_joint_residual(r, placed, g, jac ? &Jr : nullptr, jac ? &Jt : nullptr);
      if (!jac) continue;
      if (jac[0]) Eigen::Map<RowMajor>{jac[0] + 9 * i} = Jr * Jw;
      if (jac[1]) Eigen::Map<RowMajor>{jac[1] + 9 * i} = Jt;
      if (jac[2]) Eigen::Map<RowMajor>{jac[2] + 9 * i} = r.inv_sigma.asDiagonal();
    }
    return true;
  }

 private:
  const std::vector<WeightedReading>& readings_;
  const Magnet& partner_;
  double octupole_;
  bool on_proximal_;
  Eigen::Matrix3d R0_;
};

}  // namespace magdot::tracking
