#pragma once
// The constrained tracker's cost function: all sensors of one unit under the
// joint model (joint_model.h), the pose of S2 in S1 a function of the joint's
// rotation alone (common/kinematics.h JointKinematics): a hinge's angle
// about its axis, or a ball joint's rotation R0 · exp([ω]×) about its centre.
// The background is this unit's own (three parameters per unit), or one
// uniform field E in S1 shared by both units: g1 = E − E1, g2 = R12ᵀ E − E2,
// E1 and E2 the units' backgrounds at their bias recordings (each unit's
// readings have its own removed). Jacobians are analytic, through those of
// joint_model_field (tests/tracking/constrained_residual_test.cpp checks them
// with Ceres' GradientChecker).
#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "common/geometry.h"
#include "common/kinematics.h"
#include "common/rig.h"
#include "tracking/joint_model.h"
#include "tracking/weighted_reading.h"

namespace magdot::tracking {

// How the background enters: a unit's own, or the shared field.
struct BackgroundModel {
  bool shared = false;
  Eigen::Vector3d reference_uT = Eigen::Vector3d::Zero();  // shared: this unit's background at its bias recording
};

// A 3 × n derivative by the model's parameters (n ≤ 3: never on the heap).
using ParameterJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 3>;

// The pose of S2 in S1 for the model's parameters `q` (hinge: the angle in
// rad; ball: ω, rad), and its derivatives: d_rotation the right increment of
// R12 per parameter, d_translation that of t12 (mm per rad).
inline Pose constrained_pose(const JointKinematics& k, const Eigen::Matrix3d& R0, const double* q,
                             ParameterJacobian* d_rotation = nullptr, ParameterJacobian* d_translation = nullptr) {
  if (k.dof == 1) {
    const Pose p = k.hinge_pose(q[0]);
    // R(θ+δ) = R exp((1 + s) δ [Rᵀa]×); t = c1 − A c2 with A c2 = c1 − t.
    if (d_rotation) *d_rotation = (1.0 + k.skin_turn) * (p.R.transpose() * k.axis_s1);
    if (d_translation) *d_translation = k.axis_s1.cross(p.t - k.centre_s1_mm);
    return p;
  }
  const Eigen::Vector3d w(q[0], q[1], q[2]);
  const Eigen::Matrix3d B = R0 * rot_vec(w);
  const Pose p = k.ball_pose(B);
  if (d_rotation || d_translation) {
    // B's right increment a = J_r δω; R12 = B S with S = exp(s θ [u]×)
    // moves by Sᵀ a + s u δθ, and δθ = −(v × Bᵀz)·a / sin θ.
    const Eigen::Matrix3d jr = right_jacobian(w);
    if (d_rotation) {
      *d_rotation = jr;
      if (k.skin_turn != 0.0) {
        const double theta = k.ball_elevation(B), sin_theta = std::sin(theta);
        const Eigen::Matrix3d S = B.transpose() * p.R;
        Eigen::Matrix3d by_a = S.transpose();
        // At θ = 0 the skin's turn is a cone's tip: no derivative.
        if (sin_theta > 1e-9)
          by_a -= k.skin_turn * k.skin_axis_s2 *
                  k.limb_axis_s2.cross(B.transpose() * Eigen::Vector3d::UnitZ()).transpose() / sin_theta;
        *d_rotation = by_a * jr;
      }
    }
    if (d_translation) *d_translation = B * skew(k.centre_s2_mm) * jr;
  }
  return p;
}

// The model's parameters nearest `pose` (constrained_pose's start): a
// hinge's angle about its axis from the model's zero in q[0], R0 the
// identity; a ball joint's q = 0 under R0 = the bone's rotation.
inline void constrained_start(const JointKinematics& k, const Pose& pose, double* q, Eigen::Matrix3d& R0) {
  q[0] = q[1] = q[2] = 0.0;
  R0.setIdentity();
  if (k.dof == 1)
    q[0] = rot_log(pose.R * k.zero_R.transpose()).dot(k.axis_s1) / (1.0 + k.skin_turn);
  else
    R0 = k.ball_bone(pose.R);
}

// The rotation whose SPEC §2 angles are the joint's at `q`: a hinge's
// bone arc (its skin turn left out), a ball joint's bone rotation.
inline Eigen::Matrix3d joint_rotation(const JointKinematics& k, const Eigen::Matrix3d& R0, const double* q) {
  return k.dof == 1 ? k.hinge_arc(q[0]) : Eigen::Matrix3d(R0 * rot_vec(Eigen::Vector3d(q[0], q[1], q[2])));
}

inline int constrained_parameters(const JointKinematics& k) { return k.dof == 1 ? 1 : 3; }

// One unit's background under the model, with its derivatives by the field
// and by R12's right increment.
struct SideBackground {
  Eigen::Vector3d g;
  Eigen::Matrix3d by_field = Eigen::Matrix3d::Identity(), by_rotation = Eigen::Matrix3d::Zero();
};
inline SideBackground side_background(const BackgroundModel& b, bool on_proximal, const Pose& pose,
                                      const Eigen::Vector3d& field) {
  SideBackground s{field};
  if (!b.shared) return s;
  if (on_proximal) {
    s.g = field - b.reference_uT;
  } else {
    const Eigen::Vector3d seen = pose.R.transpose() * field;  // (R exp(δ))ᵀ E = RᵀE + [RᵀE]× δ
    s.g = seen - b.reference_uT;
    s.by_field = pose.R.transpose();
    s.by_rotation = skew(seen);
  }
  return s;
}

// One reading's weighted residual under the model, and (with `by_q`) its
// derivatives by the model's parameters (through the pose's, `dR`, `dt`:
// constrained_pose) and by the field.
inline Eigen::Vector3d constrained_reading_residual(const PlacedMagnet& partner, const WeightedReading& r,
                                                    const SideBackground& bg, const ParameterJacobian& dR,
                                                    const ParameterJacobian& dt, ParameterJacobian* by_q,
                                                    Eigen::Matrix3d* by_field) {
  Eigen::Matrix3d Jr, Jt;
  const Eigen::Vector3d b = placed_field(partner, r.sensor_mm, by_q ? &Jr : nullptr, by_q ? &Jt : nullptr);
  const auto W = r.inv_sigma.asDiagonal();
  if (by_q) *by_q = W * ((Jr + bg.by_rotation) * dR + Jt * dt);
  if (by_field) *by_field = W * bg.by_field;
  return (b + bg.g - r.b_uT).cwiseProduct(r.inv_sigma);
}

// Parameters: the joint's (constrained_parameters: 1 or 3) and the field (3,
// µT: the unit's background, or E). `readings`, `partner` and `model` must
// outlive the residual.
class ConstrainedUnitResidual : public ceres::CostFunction {
 public:
  ConstrainedUnitResidual(const std::vector<WeightedReading>& readings, const Magnet& partner, double octupole_mm2,
                          bool on_proximal, const JointKinematics& model, const Eigen::Matrix3d& R0,
                          BackgroundModel background)
      : readings_(readings), partner_(partner), octupole_(octupole_mm2), on_proximal_(on_proximal), model_(model),
        R0_(R0), background_(background) {
    set_num_residuals(3 * static_cast<int>(readings.size()));
    *mutable_parameter_block_sizes() = {constrained_parameters(model), 3};
  }

  bool Evaluate(double const* const* x, double* residuals, double** jac) const override {
    const int n = constrained_parameters(model_);
    const bool by_q = jac && jac[0];
    ParameterJacobian dR(3, n), dt(3, n), jq(3, n);
    const Pose pose = constrained_pose(model_, R0_, x[0], by_q ? &dR : nullptr, by_q ? &dt : nullptr);
    const SideBackground bg = side_background(background_, on_proximal_, pose, Eigen::Map<const Eigen::Vector3d>(x[1]));
    const PlacedMagnet placed = place_partner(partner_, octupole_, on_proximal_, pose);
    Eigen::Matrix3d jf;
    for (size_t i = 0; i < readings_.size(); ++i) {
      Eigen::Map<Eigen::Vector3d>{residuals + 3 * i} = constrained_reading_residual(
          placed, readings_[i], bg, dR, dt, by_q ? &jq : nullptr, jac && jac[1] ? &jf : nullptr);
      if (by_q) Eigen::Map<Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>>(jac[0] + 3 * n * i, 3, n) = jq;
      if (jac && jac[1]) Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>{jac[1] + 9 * i} = jf;
    }
    return true;
  }

 private:
  const std::vector<WeightedReading>& readings_;
  const Magnet& partner_;
  double octupole_;
  bool on_proximal_;
  const JointKinematics& model_;
  Eigen::Matrix3d R0_;
  BackgroundModel background_;
};

}  // namespace magdot::tracking
