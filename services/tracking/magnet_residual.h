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

// One reading's weighted residual (field(p, m) + g − B) / σ, and its weighted
// Jacobians by the position and by the moment vector: the arithmetic of this
// cost function, of the fixed-size solve (magnet_problem.h) and of the
// localiser's covariance.
inline Eigen::Vector3d weighted_magnet_residual(const WeightedReading& r, const Eigen::Vector3d& p_mm,
                                                const Eigen::Vector3d& m, double octupole_mm2,
                                                const Eigen::Vector3d& g, Eigen::Matrix3d* d_position,
                                                Eigen::Matrix3d* d_moment) {
  const Eigen::Vector3d b = physics::MultipoleField::field(p_mm, m, r.sensor_mm, octupole_mm2, d_position, d_moment);
  if (d_position) *d_position = r.inv_sigma.asDiagonal() * *d_position;
  if (d_moment) *d_moment = r.inv_sigma.asDiagonal() * *d_moment;
  return (b + g - r.b_uT).cwiseProduct(r.inv_sigma);
}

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
      Eigen::Map<Eigen::Vector3d>{residuals + 3 * i} =
          weighted_magnet_residual(r, p, scale_ * u, octupole_, g, jac ? &Jp : nullptr, jac ? &Jm : nullptr);
      if (!jac) continue;
      if (jac[0]) Eigen::Map<RowMajor>{jac[0] + 9 * i} = Jp;
      if (jac[1]) Eigen::Map<RowMajor>{jac[1] + 9 * i} = scale_ * Jm;
      if (jac[2]) Eigen::Map<RowMajor>{jac[2] + 9 * i} = r.inv_sigma.asDiagonal();
    }
    return true;
  }

 private:
  const std::vector<WeightedReading>& readings_;
  double scale_;
  double octupole_;
};

}  // namespace magdot::tracking
