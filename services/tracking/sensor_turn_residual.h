#pragma once
// A unit's sensors' own turns in a bundle's cost function. The iron fit maps
// each sensor onto the array's sphere, which leaves it its turn R: its
// corrected reading is R b, not b (calibration/iron_calibration.h). This
// wraps a cost function of one unit's readings, (B + g − b) / σ per reading
// as UnitResidual has it, with one more parameter block: every sensor's small
// turn ω (rad), by which its reading is turned back, b − ω × b (first order:
// a sensor's turn is a fraction of a degree). Its Jacobian by ω is
// −diag(1/σ) [b]×; the inner function's blocks are its own.
// tests/tracking/sensor_turn_residual_test.cpp checks them with Ceres'
// GradientChecker.
#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "common/geometry.h"
#include "common/rig.h"
#include "tracking/weighted_reading.h"

namespace magdot::tracking {

// Each reading's sensor number in `unit`, from its position (the readings
// carry the rig's positions); -1 where none is the unit's.
inline std::vector<int> sensor_numbers(const Unit& unit, const std::vector<WeightedReading>& readings) {
  std::vector<int> out;
  out.reserve(readings.size());
  for (const WeightedReading& r : readings) {
    int number = -1;
    for (size_t s = 0; s < unit.sensors_mm.size(); ++s)
      if (unit.sensors_mm[s] == r.sensor_mm) number = static_cast<int>(s);
    out.push_back(number);
  }
  return out;
}

// The turn ω of a sensor taken off its calibration map S: exp(−[ω]×) S.
inline Eigen::Matrix3d turned_back(const Eigen::Matrix3d& S, const Eigen::Vector3d& w) { return rot_vec(-w) * S; }

class SensorTurnResidual : public ceres::CostFunction {
 public:
  // `inner`'s residuals are `readings`' (3 per reading, in order); `sensors`
  // numbers each of them among the unit's `count` sensors.
  SensorTurnResidual(std::unique_ptr<ceres::CostFunction> inner, const std::vector<WeightedReading>& readings,
                     std::vector<int> sensors, int count)
      : inner_(std::move(inner)),
        readings_(readings),
        sensors_(std::move(sensors)),
        turns_(static_cast<int>(inner_->parameter_block_sizes().size())),
        count_(count) {
    set_num_residuals(inner_->num_residuals());
    *mutable_parameter_block_sizes() = inner_->parameter_block_sizes();
    mutable_parameter_block_sizes()->push_back(3 * count);
  }

  bool Evaluate(double const* const* x, double* residuals, double** jac) const override {
    if (!inner_->Evaluate(x, residuals, jac)) return false;
    const double* w = x[turns_];
    double* J = jac ? jac[turns_] : nullptr;
    const int cols = 3 * count_;
    if (J) std::fill(J, J + static_cast<size_t>(num_residuals()) * cols, 0.0);
    for (size_t i = 0; i < readings_.size(); ++i) {
      const int s = sensors_[i];
      if (s < 0) continue;
      const WeightedReading& r = readings_[i];
      const Eigen::Map<const Eigen::Vector3d> ws(w + 3 * s);
      Eigen::Map<Eigen::Vector3d>{residuals + 3 * i} += ws.cross(r.b_uT).cwiseProduct(r.inv_sigma);
      if (!J) continue;
      const Eigen::Matrix3d d = -(r.inv_sigma.asDiagonal() * skew(r.b_uT));
      for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 3; ++c) J[(3 * i + a) * cols + 3 * s + c] = d(a, c);
    }
    return true;
  }

 private:
  std::unique_ptr<ceres::CostFunction> inner_;
  const std::vector<WeightedReading>& readings_;
  std::vector<int> sensors_;
  const int turns_;  // the turns' block: after the inner function's
  const int count_;
};

}  // namespace magdot::tracking
