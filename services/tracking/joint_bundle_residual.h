#pragma once
// The joint bundle's cost function: ConstrainedUnitResidual (one unit's
// sensors in one frame, the pose on the joint's kinematics) with three more
// parameter blocks shared by every frame: the partner's moment vector (A·m²)
// and its centre (mm), both in the partner's frame, and the kinematics'
// moves (JointKinematics::moved). The joint's and the field's Jacobians are
// ConstrainedUnitResidual's; the others are central differences of the same
// residual (the octupole term turns with the moment's direction, and the
// kinematics enter through rotations: neither is linear).
// tests/tracking/magnet_calibration_test.cpp checks them with Ceres'
// GradientChecker.
#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <vector>

#include "common/kinematics.h"
#include "common/rig.h"
#include "tracking/constrained_residual.h"
#include "tracking/magnet_bundle_residual.h"
#include "tracking/weighted_reading.h"

namespace magdot::tracking {

// Parameters: the joint's (constrained_parameters: 1 or 3), the field (3,
// µT: the unit's background, or E), the partner's moment vector (3), its
// centre (3) and the moves of `model` (model.moves(): 6 or 8). `readings`
// and `model` must outlive the residual.
class JointBundleResidual : public ceres::CostFunction {
 public:
  JointBundleResidual(const std::vector<WeightedReading>& readings, const Magnet& partner_shape, bool octupole,
                      bool on_proximal, const JointKinematics& model, const Eigen::Matrix3d& R0,
                      BackgroundModel background)
      : readings_(readings), shape_(partner_shape), octupole_(octupole), on_proximal_(on_proximal), model_(model),
        R0_(R0), background_(background) {
    set_num_residuals(3 * static_cast<int>(readings.size()));
    *mutable_parameter_block_sizes() = {constrained_parameters(model), 3, 3, 3, model.moves()};
  }

  bool Evaluate(double const* const* x, double* residuals, double** jac) const override {
    const Eigen::Map<const Eigen::Vector3d> m(x[2]), c(x[3]);
    const int n = model_.moves();
    JointKinematics::Moves v = JointKinematics::Moves::Zero();
    v.head(n) = Eigen::Map<const Eigen::VectorXd>(x[4], n);
    if (!(m.norm() > 0)) return false;
    double* base_jac[2] = {jac ? jac[0] : nullptr, jac ? jac[1] : nullptr};
    if (!evaluate(m, c, v, x, residuals, jac ? base_jac : nullptr)) return false;
    if (!jac) return true;
    const int rows = num_residuals();
    std::vector<double> plus(rows), minus(rows);
    // Central differences in block b (2: the moment, 3: the centre, 4: the
    // moves) of `size` entries, with step h.
    const auto differences = [&](int b, int size, double h) {
      for (int k = 0; k < size; ++k) {
        Eigen::Vector3d dm = Eigen::Vector3d::Zero(), dc = Eigen::Vector3d::Zero();
        JointKinematics::Moves dv = JointKinematics::Moves::Zero();
        (b == 2 ? dm(k) : b == 3 ? dc(k) : dv(k)) = h;
        if (!evaluate(m + dm, c + dc, v + dv, x, plus.data(), nullptr) ||
            !evaluate(m - dm, c - dc, v - dv, x, minus.data(), nullptr))
          return false;
        for (int i = 0; i < rows; ++i) jac[b][size * i + k] = (plus[i] - minus[i]) / (2 * h);
      }
      return true;
    };
    if (jac[2] && !differences(2, 3, 1e-6 * m.norm())) return false;  // A·m²
    if (jac[3] && !differences(3, 3, 1e-5)) return false;              // mm
    if (jac[4] && !differences(4, n, 1e-6)) return false;              // rad, mm, per rad
    return true;
  }

 private:
  // The constrained solve's residual with the partner's moment m, its centre
  // c and the model moved by v.
  bool evaluate(const Eigen::Vector3d& m, const Eigen::Vector3d& c, const JointKinematics::Moves& v,
                double const* const* x, double* residuals, double** jac) const {
    const Magnet magnet = with_magnet(shape_, m, c);
    const JointKinematics k = model_.moved(v);
    const ConstrainedUnitResidual r(readings_, magnet, octupole_ ? magnet.octupole_mm2() : 0.0, on_proximal_, k, R0_,
                                    background_);
    return r.Evaluate(x, residuals, jac);
  }

  const std::vector<WeightedReading>& readings_;
  Magnet shape_;
  bool octupole_;
  bool on_proximal_;
  const JointKinematics& model_;
  Eigen::Matrix3d R0_;
  BackgroundModel background_;
};

}  // namespace magdot::tracking
