#pragma once
// Magnet calibration's cost function: UnitResidual (one unit's sensors in
// one frame under the joint model) with the partner's moment vector (A·m²)
// and its centre (mm), both in the partner's frame, two more parameter
// blocks shared by every frame. The pose, translation and background
// Jacobians are UnitResidual's; the magnet's are central differences of the
// same field (the octupole term turns with the moment's direction, so the
// field is not linear in it).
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
// ... and its centre at p (mm).
inline Magnet with_magnet(const Magnet& shape, const Eigen::Vector3d& m, const Eigen::Vector3d& p) {
  Magnet out = with_moment(shape, m);
  out.position_mm = p;
  return out;
}

// Parameters: ω (rad, the rotation R0 · exp([ω]×) of S2 in S1), t12 (mm),
// the unit's background (µT), the partner's moment vector (A·m²) and its
// centre (mm).
class MagnetBundleResidual : public ceres::CostFunction {
 public:
  MagnetBundleResidual(const std::vector<WeightedReading>& readings, const Magnet& partner_shape, bool octupole,
                       bool on_proximal, const Eigen::Matrix3d& R0)
      : readings_(readings), shape_(partner_shape), octupole_(octupole), on_proximal_(on_proximal), R0_(R0) {
    set_num_residuals(3 * static_cast<int>(readings.size()));
    *mutable_parameter_block_sizes() = {3, 3, 3, 3, 3};
  }

  bool Evaluate(double const* const* x, double* residuals, double** jac) const override {
    const Eigen::Map<const Eigen::Vector3d> w(x[0]), t(x[1]), m(x[3]), c(x[4]);
    if (!(m.norm() > 0)) return false;
    const double oct = octupole_ ? shape_.octupole_mm2() : 0.0;
    // The pose, translation and background blocks are UnitResidual's with this magnet.
    const UnitResidual base(readings_, with_magnet(shape_, m, c), oct, on_proximal_, R0_);
    double* base_jac[3] = {jac ? jac[0] : nullptr, jac ? jac[1] : nullptr, jac ? jac[2] : nullptr};
    if (!base.Evaluate(x, residuals, jac ? base_jac : nullptr)) return false;
    if (!jac || (!jac[3] && !jac[4])) return true;
    const Pose pose{R0_ * rot_vec(w), t};
    const double hm = 1e-6 * m.norm(), hc = 1e-5;  // A·m², mm
    for (size_t i = 0; i < readings_.size(); ++i) {
      const WeightedReading& r = readings_[i];
      const auto field = [&](const Eigen::Vector3d& mm, const Eigen::Vector3d& cc) {
        return joint_model_field(with_magnet(shape_, mm, cc), oct, on_proximal_, pose, r.sensor_mm, nullptr, nullptr);
      };
      Eigen::Matrix3d Jm, Jc;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
        Jm.col(k) = (field(m + hm * e, c) - field(m - hm * e, c)) / (2 * hm);
        Jc.col(k) = (field(m, c + hc * e) - field(m, c - hc * e)) / (2 * hc);
      }
      if (jac[3]) Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>{jac[3] + 9 * i} = r.inv_sigma.asDiagonal() * Jm;
      if (jac[4]) Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>{jac[4] + 9 * i} = r.inv_sigma.asDiagonal() * Jc;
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
