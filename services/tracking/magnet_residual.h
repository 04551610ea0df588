#pragma once
// The localiser's cost function (MagDot paper Eq. 13): one unit's weighted
// residuals (field(p, s·u) + g − B) / σ over all its sensors, the field a
// dipole (Eq. 12) or dipole and octupole, with analytic Jacobians
// (tests/tracking/magnet_residual_test.cpp checks them with Ceres'
// GradientChecker).
#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <vector>

#include "common/physics/multipole_field.h"
#include "tracking/weighted_reading.h"

namespace magdot::tracking {

// Parameters: the magnet's position (mm), its moment (the direction when
// `scale` is the fixed magnitude, the moment vector itself when `scale` is
// 1) and the background field (µT). `readings` must outlive the residual.
class MagnetResidual : public ceres::CostFunction {
 public:
  MagnetResidual(const std::vector<WeightedReading>& readings, double scale, double octupole_mm2)
      : readings_(readings), scale_(scale), octupole_(octupole_mm2) {
    set_num_residuals(3 * static_cast<int>(readings.size()));
    *mutable_parameter_block_sizes() = {3, 3, 3};  // position, moment (direction), background
  }

  bool Evaluate(double const* const* x, double* residuals, double** jac) const override {
    const Eigen::Map<const Eigen::Vector3d> p(x[0]), u(x[1]), g(x[2]);
    using RowMajor = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
    Eigen::Matrix3d Jp, Jm;
    for (size_t i = 0; i < readings_.size(); ++i) {
      const WeightedReading& r = readings_[i];
      const Eigen::Vector3d b = physics::MultipoleField::field(p, scale_ * u, r.sensor_mm, octupole_,
                                                               jac ? &Jp : nullptr, jac ? &Jm : nullptr);
      Eigen::Map<Eigen::Vector3d>{residuals + 3 * i} = (b + g - r.b_uT).cwiseProduct(r.inv_sigma);
      if (!jac) continue;
      const auto W = r.inv_sigma.asDiagonal();
      if (jac[0]) Eigen::Map<RowMajor>{jac[0] + 9 * i} = W * Jp;
      if (jac[1]) Eigen::Map<RowMajor>{jac[1] + 9 * i} = W * (scale_ * Jm);
      if (jac[2]) Eigen::Map<RowMajor>{jac[2] + 9 * i} = W * Eigen::Matrix3d::Identity();
    }
    return true;
  }

 private:
  const std::vector<WeightedReading>& readings_;
  double scale_;
  double octupole_;
};

}  // namespace magdot::tracking
