#include "tracking/crlb.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/physics/multipole_field.h"
#include "tracking/joint_model.h"
#include "tracking/small_cholesky.h"

namespace magdot::tracking {

using physics::DipoleField;

namespace {

constexpr int kParams = 12;  // rotation (3), translation (3), background in S1 (3), in S2 (3)
using Params = Eigen::Matrix<double, kParams, 1>;

Pose perturbed(const Pose& p, const Params& x) {
  return {p.R * rot_vec(x.segment<3>(0)), p.t + x.segment<3>(3)};
}

// Partner-magnet field at every sensor of both units, stacked (b), and its
// Jacobian (J) with respect to the parameters at x = 0.
void predict(const Unit& u1, const Unit& u2, const Pose& p, Eigen::VectorXd& b,
             Eigen::Matrix<double, Eigen::Dynamic, kParams>& J) {
  const size_t rows = 3 * (u1.sensors_mm.size() + u2.sensors_mm.size());
  b.resize(rows);
  J.setZero(rows, kParams);
  size_t row = 0;
  Eigen::Matrix3d Jr, Jt;
  for (const auto* u : {&u1, &u2}) {
    const bool on_proximal = u == &u1;
    const Magnet& partner = on_proximal ? u2.magnet : u1.magnet;
    for (const auto& s : u->sensors_mm) {
      b.segment<3>(row) = joint_model_field(partner, partner.octupole_mm2(), on_proximal, p, s, &Jr, &Jt);
      J.block<3, 3>(row, 0) = Jr;
      J.block<3, 3>(row, 3) = Jt;
      J.block<3, 3>(row, on_proximal ? 6 : 9).setIdentity();
      row += 3;
    }
  }
}

// The Fisher information about the twelve parameters at the truth. Noise
// per reading: σ grows with the whole field at the sensor, the unit's own
// magnet included (SPEC §1); clipped axes carry no information.
Eigen::Matrix<double, kParams, kParams> fisher(const Unit& u1, const Unit& u2, const Pose& truth, const SensorModel& model) {
  Eigen::VectorXd b0;
  Eigen::Matrix<double, Eigen::Dynamic, kParams> J;
  predict(u1, u2, truth, b0, J);
  Eigen::VectorXd weight(b0.size());
  size_t row = 0;
  for (const auto* u : {&u1, &u2}) {
    for (const auto& s : u->sensors_mm) {
      const Eigen::Vector3d total =
          b0.segment<3>(row) +
          physics::MultipoleField::field(u->magnet.position_mm, u->magnet.moment(), s, u->magnet.octupole_mm2());
      const double sigma = model.sigma_uT(total.norm());
      for (int a = 0; a < 3; ++a)
        weight[row + a] = model.axis_clipped(total, a) ? 0.0 : 1.0 / (sigma * sigma);
      row += 3;
    }
  }
  return J.transpose() * weight.asDiagonal() * J;
}

// F is symmetric positive semi-definite: a pivot of its Cholesky factor at
// 1e-12 of its largest diagonal entry or below means a direction the
// readings do not see (false).
template <typename Matrix>
bool invert(const Matrix& F, Matrix& Finv) {
  Matrix L;
  if (!cholesky(F, L, 1e-12)) return false;
  cholesky_inverse(L, Finv);
  return true;
}

AngleBound unobservable() {
  AngleBound out;
  out.observable = false;
  out.sigma_theta_deg = out.sigma_phi_deg = std::numeric_limits<double>::infinity();
  return out;
}

// The twelve parameters (perturbed()'s) of `p` about `truth`.
Params parameters_of(const Pose& truth, const Pose& p) {
  Params x = Params::Zero();
  x.segment<3>(0) = rot_log(truth.R.transpose() * p.R);
  x.segment<3>(3) = p.t - truth.t;
  return x;
}

}  // namespace

AngleBound joint_angle_crlb(const Unit& u1, const Unit& u2, const Joint& joint, const Pose& truth,
                            const SensorModel& model) {
  return angle_bound(joint, truth, fisher(u1, u2, truth, model));
}

AngleBound angle_bound(const Joint& joint, const Pose& truth, const Eigen::Matrix<double, 12, 12>& information) {
  // The angles depend on the rotation alone: their gradient by central
  // differences of the SPEC §2 definitions.
  Eigen::Matrix<double, 2, kParams> G = Eigen::Matrix<double, 2, kParams>::Zero();
  constexpr double kStep = 1e-6;  // rad
  for (int k = 0; k < 3; ++k) {
    Params dx = Params::Zero();
    dx[k] = kStep;
    const Angles ap = joint_angles(joint, perturbed(truth, dx).R);
    const Angles am = joint_angles(joint, perturbed(truth, -dx).R);
    G(0, k) = wrap_deg(ap.theta_deg - am.theta_deg) / (2 * kStep);
    G(1, k) = wrap_deg(ap.phi_deg - am.phi_deg) / (2 * kStep);
  }
  Eigen::Matrix<double, kParams, kParams> Finv;
  if (!invert(information, Finv)) return unobservable();
  const Eigen::Matrix2d C = G.lazyProduct(Finv).lazyProduct(G.transpose());
  AngleBound out;
  out.covariance = Finv;
  out.sigma_theta_deg = std::sqrt(std::max(0.0, C(0, 0)));
  out.sigma_phi_deg = joint.dof == 2 ? std::sqrt(std::max(0.0, C(1, 1))) : 0.0;
  return out;
}

namespace {
// Below this θ (deg) a ball's twist and φ turn about the same axis.
constexpr double kMinTiltForTwist_deg = 1e-3;
}  // namespace

AngleBound joint_angle_crlb(const Unit& u1, const Unit& u2, const Joint& joint, const Pose& truth,
                            const SensorModel& model, BoundModel m, const JointTruth& jt) {
  if (m == BoundModel::kFree) return joint_angle_crlb(u1, u2, joint, truth, model);
  if (!jt.geometry) throw std::invalid_argument("a joint model's bound needs the joint's geometry");
  // The model's parameters: the rotations (rad), then a background per unit
  // (kJoint) or the one field in S1 (kJointField). A ball joint's model is
  // its centre, so its rotations are θ, φ and the unit's turn about the limb
  // (the twist, which SPEC §2 does not report but every frame solves). M
  // maps them to the twelve: the pose moves along the kinematics, b2 = R12ᵀ b1.
  // At θ = 0 the twist is φ's own turn, not one more.
  const int dof = joint.dof, rotations = dof == 2 && jt.angles.theta_deg > kMinTiltForTwist_deg ? 3 : dof;
  const int k = rotations + (m == BoundModel::kJoint ? 6 : 3);
  Eigen::Matrix<double, kParams, Eigen::Dynamic> M = Eigen::Matrix<double, kParams, Eigen::Dynamic>::Zero(kParams, k);
  // The unit rides on the skin: bone · off · skin(angles), its mounting off
  // as `truth` shows it, and the skin's turn with the angle is known to the
  // model (calibrated), so the bound is the bone's angle's.
  const JointGeometry& g = *jt.geometry;
  const Pose off = g.relative_pose(jt.angles).inverse() * truth * g.skin_turn(jt.angles).inverse();
  auto unit_pose = [&](const JointGeometry& at, const Angles& a) {
    return at.relative_pose(a) * off * at.skin_turn(a);
  };
  constexpr double kStep = 1e-6;  // rad
  for (int a = 0; a < rotations; ++a) {
    JointGeometry gp = g, gm = g;
    Angles plus = jt.angles, minus = jt.angles;
    double& up = a == 0 ? plus.theta_deg : a == 1 ? plus.phi_deg : gp.twist_deg;
    double& down = a == 0 ? minus.theta_deg : a == 1 ? minus.phi_deg : gm.twist_deg;
    up += rad2deg(kStep);
    down -= rad2deg(kStep);
    const Pose pp = unit_pose(gp, plus), pm = unit_pose(gm, minus);
    M.col(a) = (parameters_of(truth, pp) - parameters_of(truth, pm)) / (2 * kStep);
    if (m == BoundModel::kJointField)
      M.col(a).segment<3>(9) = (pp.R.transpose() - pm.R.transpose()) * jt.uniform_s1_uT / (2 * kStep);
  }
  M.block<3, 3>(6, rotations).setIdentity();
  if (m == BoundModel::kJoint)
    M.block<3, 3>(9, rotations + 3).setIdentity();
  else
    M.block<3, 3>(9, rotations) = truth.R.transpose();
  Eigen::MatrixXd Finv;
  if (!invert(Eigen::MatrixXd(M.transpose() * fisher(u1, u2, truth, model) * M), Finv)) return unobservable();
  AngleBound out;
  out.covariance = M * Finv * M.transpose();
  out.sigma_theta_deg = rad2deg(std::sqrt(std::max(0.0, Finv(0, 0))));
  out.sigma_phi_deg = dof == 2 ? rad2deg(std::sqrt(std::max(0.0, Finv(1, 1)))) : 0.0;
  return out;
}

}  // namespace magdot::tracking
