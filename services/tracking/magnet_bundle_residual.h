#pragma once
// Magnet calibration's cost function: UnitResidual (one unit's sensors in
// one frame under the joint model) with the partner's moment vector (A·m²,
// in the partner's frame) one more parameter block, shared by every frame.
// The pose, translation and background Jacobians are UnitResidual's; the
// moment's are central differences of the same field (the octupole term
// turns with the moment's direction, so the field is not linear in it).
// tests/tracking/magnet_calibration_test.cpp checks them with Ceres'
// GradientChecker.
#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <vector>

#include "common/geometry.h"
#include "common/rig.h"
#include "tracking/joint_model.h"
#include "tracking/unit_residual.h"
#include "tracking/weighted_reading.h"

namespace magdot::tracking {

// `shape` with the moment vector m (A·m²): its direction and size.
inline Magnet with_moment(const Magnet& shape, const Eigen::Vector3d& m) {
  Magnet out = shape;
  out.moment_Am2 = m.norm();
  out.moment_dir = m / out.moment_Am2;
  return out;
}

// Parameters: ω (rad, the rotation R0 · exp([ω]×) of S2 in S1), t12 (mm),
// the unit's background (µT) and the partner's moment vector (A·m²).
class MagnetBundleResidual : public ceres::CostFunction {
 public:
  MagnetBundleResidual(const std::vector<WeightedReading>& readings, const Magnet& partner_shape, bool octupole,
                       bool on_proximal, const Eigen::Matrix3d& R0)
      : readings_(readings), shape_(partner_shape), octupole_(octupole), on_proximal_(on_proximal), R0_(R0) {
    set_num_residuals(3 * static_cast<int>(readings.size()));
    *mutable_parameter_block_sizes() = {3, 3, 3, 3};
  }

  bool Evaluate(double const* const* x, double* residuals, double** jac) const override {
    const Eigen::Map<const Eigen::Vector3d> w(x[0]), t(x[1]), m(x[3]);
    if (!(m.norm() > 0)) return false;
    const double oct = octupole_ ? shape_.octupole_mm2() : 0.0;
    // The pose, translation and background blocks are UnitResidual's with this moment.
    const UnitResidual base(readings_, with_moment(shape_, m), oct, on_proximal_, R0_);
    double* base_jac[3] = {jac ? jac[0] : nullptr, jac ? jac[1] : nullptr, jac ? jac[2] : nullptr};
    if (!base.Evaluate(x, residuals, jac ? base_jac : nullptr)) return false;
    if (!jac || !jac[3]) return true;
    const Pose pose{R0_ * rot_vec(w), t};
    const double h = 1e-6 * m.norm();
    for (size_t i = 0; i < readings_.size(); ++i) {
      const WeightedReading& r = readings_[i];
      const auto field = [&](const Eigen::Vector3d& mm) {
        return joint_model_field(with_moment(shape_, mm), oct, on_proximal_, pose, r.sensor_mm, nullptr, nullptr);
      };
      Eigen::Matrix3d Jm;
      for (int k = 0; k < 3; ++k) {
        Eigen::Vector3d step = Eigen::Vector3d::Zero();
        step[k] = h;
        Jm.col(k) = (field(m + step) - field(m - step)) / (2 * h);
      }
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>{jac[3] + 9 * i} = r.inv_sigma.asDiagonal() * Jm;
    }
    return true;
  }

 private:
  const std::vector<WeightedReading>& readings_;
  Magnet shape_;
  bool octupole_;
  bool on_proximal_;
  Eigen::Matrix3d R0_;
};

}  // namespace magdot::tracking
