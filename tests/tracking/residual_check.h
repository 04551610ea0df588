#pragma once
// Shared by the cost functions' tests: one unit's readings on the elbow
// rig, and Ceres' GradientChecker run on a cost function, with a wrapper
// that spoils its Jacobians so each test shows the check can fail.
#include <ceres/cost_function.h>
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <vector>

#include "common/rig.h"
#include "tracking/weighted_reading.h"

namespace magdot::tracking::test {

// The unit's sensors, each reading some field with σ = 0.5 µT; one axis
// clipped (weight 0).
inline std::vector<WeightedReading> readings_of(const Unit& u) {
  std::vector<WeightedReading> r;
  for (size_t i = 0; i < u.sensors_mm.size(); ++i)
    r.push_back({u.sensors_mm[i], Eigen::Vector3d(30.0 + i, -20.0 + 3.0 * i, 45.0 - 2.0 * i), Eigen::Vector3d::Constant(2.0)});
  r[1].inv_sigma.y() = 0.0;
  return r;
}

// Whether the analytic Jacobians of `f` at `x` agree with the checker's
// central differences to `precision`, relative to each block's largest
// entry (an entry that is zero but for rounding has no relative error of
// its own to speak of); the checker's report on failure.
inline ::testing::AssertionResult jacobians_agree(const ceres::CostFunction& f, const std::vector<const double*>& x,
                                                  double precision = 1e-6) {
  ceres::NumericDiffOptions nd;
  const ceres::GradientChecker checker(&f, static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), nd);
  ceres::GradientChecker::ProbeResults results;
  checker.Probe(x.data(), precision, &results);
  if (!results.return_value) return ::testing::AssertionFailure() << "the cost function failed to evaluate";
  for (size_t b = 0; b < results.jacobians.size(); ++b) {
    const double scale = results.numeric_jacobians[b].cwiseAbs().maxCoeff();
    const double error = (results.jacobians[b] - results.numeric_jacobians[b]).cwiseAbs().maxCoeff();
    if (!(error <= precision * scale))
      return ::testing::AssertionFailure() << "block " << b << ": error " << error << " against entries up to "
                                           << scale << "\n" << results.error_log;
  }
  return ::testing::AssertionSuccess();
}

// `f` with every Jacobian entry off by 1 %: what a sign or a factor wrong
// looks like to the checker.
class SpoiledJacobians : public ceres::CostFunction {
 public:
  explicit SpoiledJacobians(const ceres::CostFunction& f) : f_(f) {
    set_num_residuals(f.num_residuals());
    *mutable_parameter_block_sizes() = f.parameter_block_sizes();
  }
  bool Evaluate(double const* const* x, double* residuals, double** jac) const override {
    if (!f_.Evaluate(x, residuals, jac)) return false;
    if (!jac) return true;
    for (size_t b = 0; b < parameter_block_sizes().size(); ++b)
      if (jac[b])
        for (int k = 0; k < num_residuals() * parameter_block_sizes()[b]; ++k) jac[b][k] *= 1.01;
    return true;
  }

 private:
  const ceres::CostFunction& f_;
};

}  // namespace magdot::tracking::test
