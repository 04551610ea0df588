#include "tracking/joint_tracker.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <memory>
#include <stdexcept>

#include "tracking/constrained_pose_problem.h"
#include "tracking/constrained_residual.h"
#include "tracking/joint_model.h"
#include "tracking/joint_pose_problem.h"
#include "tracking/levenberg_marquardt.h"
#include "tracking/paper_angles.h"
#include "tracking/solver_options.h"
#include "tracking/unit_residual.h"

namespace magdot::tracking {
namespace {

// A frame is flagged when its χ² lies beyond what noise alone gives in one
// frame of a thousand.
constexpr double kResidualConfidence = 0.999;
// The window sums overlapping frames, so its test is set stricter.
constexpr double kWindowConfidence = 0.9999;

bool saturated(const std::vector<WeightedReading>& a) {
  for (const auto& r : a)
    if ((r.inv_sigma.array() == 0).any()) return true;
  return false;
}

MagnetView view(const MagnetEstimate& e) { return {e.position_mm, e.moment_dir}; }


}  // namespace

JointTracker::JointTracker(const Rig& rig, const Joint& joint, Method method, LocalizerOptions options)
    : joint_(joint),
      u1_(*rig.find_unit(joint.proximal)),
      u2_(*rig.find_unit(joint.distal)),
      method_(method),
      options_(options),
      loc1_(u2_.magnet, options),
      loc2_(u1_.magnet, options) {}

const Magnet& JointTracker::partner_of(bool on_proximal) const { return on_proximal ? u2_.magnet : u1_.magnet; }

double JointTracker::octupole_of(const Magnet& m) const {
  return options_.field == FieldModel::kOctupole ? m.octupole_mm2() : 0.0;
}

void JointTracker::set_background_reference(const Eigen::Vector3d& proximal_uT, const Eigen::Vector3d& distal_uT) {
  reference_ = std::make_pair(proximal_uT, distal_uT);
}

void JointTracker::set_kinematics(const JointKinematics& k) {
  if (k.dof != joint_.dof)
    throw std::invalid_argument("joint " + joint_.id + ": kinematics of " + std::to_string(k.dof) + " DoF");
  kinematics_ = k;
  previous_.reset();
}

std::optional<Pose> JointTracker::initial_pose(const std::vector<WeightedReading>& p,
                                               const std::vector<WeightedReading>& d, JointEstimate& e) {
  e.seen_by_proximal = loc1_.solve(p);
  e.seen_by_distal = loc2_.solve(d);
  if (!e.seen_by_proximal || !e.seen_by_distal) return std::nullopt;
  if (e.seen_by_proximal->global_start || e.seen_by_distal->global_start) e.quality |= kQualityRestarted;
  const MagnetBaseline b = magnet_baseline(u1_, u2_, view(*e.seen_by_proximal), view(*e.seen_by_distal));
  if (method_ == Method::kPaper) {
    e.angles = joint_.dof == 1 ? Angles{paper_hinge_angle_deg(b), 0.0}
                               : paper_ball_angles(joint_, u2_, b, view(*e.seen_by_proximal));
  }
  // R12 by the paper's 2-DoF construction, then t12 from where unit 1 saw magnet 2.
  Pose pose;
  pose.R = paper_rotation(u2_, b, view(*e.seen_by_proximal));
  pose.t = e.seen_by_proximal->position_mm - pose.R * u2_.magnet.position_mm;
  return pose;
}

std::optional<JointEstimate> JointTracker::update(const std::vector<WeightedReading>& p,
                                                  const std::vector<WeightedReading>& d) {
  JointEstimate e;
  if (saturated(p) || saturated(d)) e.quality |= kQualitySaturated;
  if (method_ == Method::kPaper) return paper_update(p, d, e);
  if (kinematics_) return constrained_update(p, d, e);
  std::optional<Pose> start = previous_;
  if (!start) {
    start = initial_pose(p, d, e);
    if (!start) return std::nullopt;
  }
  const std::optional<PoseSolve> best = solve_with_restart(p, d, *start, e);
  if (!best) return std::nullopt;
  e.s2_in_s1 = best->pose;
  e.chi2_per_dof = best->chi2_per_dof;
  g1_ = best->g1;
  g2_ = best->g2;
  const int dof = best->dof;
  if (dof > 0 && e.chi2_per_dof * dof > chi2_quantile(dof, kResidualConfidence)) e.quality |= kQualityResidual;
  previous_ = e.s2_in_s1;
  e.joint_R = e.s2_in_s1.R;
  e.angles = joint_angles(joint_, e.joint_R);
  e.sigma = angle_bound(joint_, e.s2_in_s1, best->information);
  if (reference_) test_uniform_field(e);
  return e;
}

std::optional<JointEstimate> JointTracker::paper_update(const std::vector<WeightedReading>& p,
                                                        const std::vector<WeightedReading>& d, JointEstimate& e) {
  const auto pose = initial_pose(p, d, e);
  if (!pose) return std::nullopt;
  e.s2_in_s1 = *pose;
  e.joint_R = pose->R;
  const double chi = e.seen_by_proximal->chi2 + e.seen_by_distal->chi2;
  const int dof = e.seen_by_proximal->dof + e.seen_by_distal->dof;
  e.chi2_per_dof = dof > 0 ? chi / dof : 0.0;
  if (dof > 0 && chi > chi2_quantile(dof, kResidualConfidence)) e.quality |= kQualityResidual;
  e.sigma = joint_angle_crlb(u1_, u2_, joint_, e.s2_in_s1, model_);
  return e;
}

std::optional<JointTracker::PoseSolve> JointTracker::solve_pose(const std::vector<WeightedReading>& p,
                                                                const std::vector<WeightedReading>& d,
                                                                const Pose& from, const Eigen::Vector3d& g1_0,
                                                                const Eigen::Vector3d& g2_0) const {
  const int active = active_axes(p) + active_axes(d);
  if (active < 18) return std::nullopt;
  const Magnet& m2 = partner_of(true);
  const Magnet& m1 = partner_of(false);
  JointPoseProblem problem({&p, &m2, octupole_of(m2)}, {&d, &m1, octupole_of(m1)}, from, g1_0, g2_0);
  PoseSolve out;
  double cost;
  const StopRules stop{options_.max_iterations, options_.joint_function_tolerance, options_.parameter_tolerance};
  if (options_.frame_solver == FrameSolver::kFixedSize) {
    cost = levenberg_marquardt<JointPoseProblem::kParams>(problem, lm_options(stop), &out.information).cost;
  } else {
    double w[3] = {0, 0, 0};
    double t[3] = {from.t.x(), from.t.y(), from.t.z()};
    double g1[3] = {g1_0.x(), g1_0.y(), g1_0.z()}, g2[3] = {g2_0.x(), g2_0.y(), g2_0.z()};
    ceres::Problem cp;
    cp.AddResidualBlock(new UnitResidual(p, m2, octupole_of(m2), true, from.R), nullptr, w, t, g1);
    cp.AddResidualBlock(new UnitResidual(d, m1, octupole_of(m1), false, from.R), nullptr, w, t, g2);
    ceres::Solver::Summary summary;
    ceres::Solve(small_problem_options(stop), &cp, &summary);
    problem.set_state({from.R * rot_vec(Eigen::Vector3d(w[0], w[1], w[2])), Eigen::Vector3d(t[0], t[1], t[2])},
                      Eigen::Vector3d(g1[0], g1[1], g1[2]), Eigen::Vector3d(g2[0], g2[1], g2[2]));
    JointPoseProblem::Vector grad;
    cost = problem.linearize(out.information, grad);
  }
  out.pose = problem.pose();
  out.g1 = problem.background(0);
  out.g2 = problem.background(1);
  out.dof = active - 12;
  out.chi2_per_dof = out.dof > 0 ? 2.0 * cost / out.dof : 0.0;
  return out;
}

std::optional<JointTracker::PoseSolve> JointTracker::solve_with_restart(const std::vector<WeightedReading>& p,
                                                                        const std::vector<WeightedReading>& d,
                                                                        const Pose& start, JointEstimate& e) {
  std::optional<PoseSolve> best = solve_pose(p, d, start, g1_, g2_);
  if (!best) return std::nullopt;
  if (!previous_) return escape_mirror(p, d, start, best);
  // A lost track (χ² beyond the noise) is started once more from the two
  // localisations, and the better of the two kept.
  if (best->chi2_per_dof > options_.lost_chi2_per_dof) {
    loc1_.reset();
    loc2_.reset();
    if (const auto again = initial_pose(p, d, e)) {
      e.quality |= kQualityRestarted;
      const auto retry = solve_pose(p, d, *again, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
      if (retry && retry->chi2_per_dof < best->chi2_per_dof) best = retry;
      best = escape_mirror(p, d, *again, best);
    }
  }
  return best;
}

std::optional<JointTracker::PoseSolve> JointTracker::escape_mirror(const std::vector<WeightedReading>& p,
                                                                   const std::vector<WeightedReading>& d,
                                                                   const Pose& start,
                                                                   std::optional<PoseSolve> best) const {
  if (best && !(best->chi2_per_dof > options_.lost_chi2_per_dof)) return best;
  // Each turn keeps where unit 1 saw magnet 2 (initial_pose's t12).
  const Eigen::Vector3d m2 = partner_of(true).position_mm, seen = start.t + start.R * m2;
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Matrix3d half = Eigen::AngleAxisd(kPi, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
    for (const Eigen::Matrix3d& R : {Eigen::Matrix3d(half * start.R), Eigen::Matrix3d(start.R * half)}) {
      const auto s = solve_pose(p, d, {R, seen - R * m2}, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
      if (s && (!best || s->chi2_per_dof < best->chi2_per_dof)) best = s;
    }
  }
  return best;
}

std::optional<JointTracker::PoseSolve> JointTracker::free_start(const std::vector<WeightedReading>& p,
                                                                const std::vector<WeightedReading>& d,
                                                                JointEstimate& e) {
  const auto start = initial_pose(p, d, e);
  if (!start) return std::nullopt;
  return escape_mirror(p, d, *start, solve_pose(p, d, *start, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()));
}

std::optional<JointEstimate> JointTracker::constrained_update(const std::vector<WeightedReading>& p,
                                                              const std::vector<WeightedReading>& d,
                                                              JointEstimate& e) {
  std::optional<ConstrainedSolve> best;
  if (previous_) best = solve_constrained(p, d, *previous_, g1_, g2_);
  // No track yet, or a lost one: the free solve from fresh localisations
  // gives the start, and the better of the two is kept.
  if (!best || (best->chi2_per_dof > options_.lost_chi2_per_dof)) {
    if (previous_) {
      loc1_.reset();
      loc2_.reset();
      e.quality |= kQualityRestarted;
    }
    if (const auto f = free_start(p, d, e)) {
      const auto again = solve_constrained(p, d, f->pose, f->g1, f->g2);
      if (again && (!best || again->chi2_per_dof < best->chi2_per_dof)) best = again;
    }
  }
  if (!best) return std::nullopt;
  e.s2_in_s1 = best->pose;
  e.chi2_per_dof = best->chi2_per_dof;
  g1_ = best->g1;
  g2_ = best->g2;
  if (best->dof > 0 && e.chi2_per_dof * best->dof > chi2_quantile(best->dof, kResidualConfidence))
    e.quality |= kQualityResidual;
  previous_ = e.s2_in_s1;
  const int n = constrained_parameters(*kinematics_);
  const Eigen::Matrix3d& R0 = best->R0;
  e.joint_R = joint_rotation(*kinematics_, R0, best->q.data());
  e.angles = joint_angles(joint_, e.joint_R);
  // SPEC §2's angles' σ from the model parameters' covariance at the
  // estimate (the solve's own Jacobian), through their derivatives.
  Eigen::Matrix<double, 2, Eigen::Dynamic> G(2, n);
  constexpr double kStep = 1e-6;  // rad
  for (int j = 0; j < n; ++j) {
    Eigen::Vector3d plus = best->q, minus = best->q;
    plus[j] += kStep;
    minus[j] -= kStep;
    const Angles ap = joint_angles(joint_, joint_rotation(*kinematics_, R0, plus.data()));
    const Angles am = joint_angles(joint_, joint_rotation(*kinematics_, R0, minus.data()));
    G(0, j) = wrap_deg(ap.theta_deg - am.theta_deg) / (2 * kStep);
    G(1, j) = wrap_deg(ap.phi_deg - am.phi_deg) / (2 * kStep);
  }
  const Eigen::Matrix2d C = G * best->q_covariance.topLeftCorner(n, n) * G.transpose();
  e.sigma = AngleBound{};
  e.sigma.observable = C.allFinite();
  e.sigma.sigma_theta_deg = std::sqrt(std::max(0.0, C(0, 0)));
  e.sigma.sigma_phi_deg = joint_.dof == 2 ? std::sqrt(std::max(0.0, C(1, 1))) : 0.0;
  if (reference_)
    e.field_mismatch_uT = ((g1_ + reference_->first) - e.s2_in_s1.R * (g2_ + reference_->second)).norm();
  return e;
}

Eigen::Vector3d JointTracker::refit_background(const std::vector<WeightedReading>& readings, bool on_proximal,
                                               const Pose& pose) const {
  const Magnet& partner = partner_of(on_proximal);
  const double octupole = octupole_of(partner);
  const PlacedMagnet placed = place_partner(partner, octupole, on_proximal, pose);
  Eigen::Vector3d num = Eigen::Vector3d::Zero(), den = Eigen::Vector3d::Zero();
  for (const auto& r : readings) {
    const Eigen::Vector3d w2 = r.inv_sigma.cwiseProduct(r.inv_sigma);
    const Eigen::Vector3d b = placed_field(placed, r.sensor_mm, nullptr, nullptr);
    num += w2.cwiseProduct(r.b_uT - b);
    den += w2;
  }
  return num.cwiseQuotient(den.cwiseMax(1e-300));
}

namespace {

// The constrained solve on the fixed-size Levenberg–Marquardt, from and
// back into the state q, x1, x2 (x2 unused with a shared field): its cost at
// the solution, and the parameters' information there.
template <int kJoint, bool kShared>
double solve_fixed(const ConstrainedSide (&sides)[2], const JointKinematics& k, const Eigen::Matrix3d& R0,
                   const StopRules& stop, double* q, double* x1, double* x2, Eigen::MatrixXd& info) {
  using Problem = ConstrainedPoseProblem<kJoint, kShared>;
  Problem problem(sides[0], sides[1], k, R0, Eigen::Map<typename Problem::Joint>(q), Eigen::Map<Eigen::Vector3d>(x1),
                  Eigen::Map<Eigen::Vector3d>(x2));
  typename Problem::Matrix H;
  const double cost = levenberg_marquardt<Problem::kParams>(problem, lm_options(stop), &H).cost;
  Eigen::Map<typename Problem::Joint> q_out(q);
  Eigen::Map<Eigen::Vector3d> f1_out(x1), f2_out(x2);
  q_out = problem.joint();
  f1_out = problem.field(0);
  if (!kShared) f2_out = problem.field(1);
  info = H;
  return cost;
}

}  // namespace

std::optional<JointTracker::ConstrainedSolve> JointTracker::solve_constrained(const std::vector<WeightedReading>& p,
                                                                              const std::vector<WeightedReading>& d,
                                                                              const Pose& start,
                                                                              const Eigen::Vector3d& g1_0,
                                                                              const Eigen::Vector3d& g2_0) const {
  const JointKinematics& k = *kinematics_;
  const int n = constrained_parameters(k);
  const bool shared = reference_.has_value();
  double q[3];
  Eigen::Matrix3d R0;
  constrained_start(k, start, q, R0);
  Eigen::Vector3d f1 = g1_0, f2 = g2_0;
  if (shared) f1 = g1_0 + reference_->first;  // E: the field in S1
  double x1[3] = {f1.x(), f1.y(), f1.z()}, x2[3] = {f2.x(), f2.y(), f2.z()};
  ConstrainedSide sides[2];
  int active = 0;
  for (const auto* side : {&p, &d}) {
    const bool prox = side == &p;
    active += active_axes(*side);
    const Magnet& partner = partner_of(prox);
    BackgroundModel bg;
    bg.shared = shared;
    if (shared) bg.reference_uT = prox ? reference_->first : reference_->second;
    sides[prox ? 0 : 1] = {side, &partner, octupole_of(partner), bg};
  }
  const int params = n + (shared ? 3 : 6);
  if (active < params + 6) return std::nullopt;
  const StopRules stop{options_.max_iterations, options_.joint_function_tolerance, options_.parameter_tolerance};
  // The Fisher information of the parameters at the solution, from the
  // residuals' own Jacobians: the fixed-size solve's last linearisation, or
  // evaluated once more after Ceres'.
  Eigen::MatrixXd info;
  double cost;
  if (options_.frame_solver == FrameSolver::kFixedSize) {
    if (n == 1)
      cost = shared ? solve_fixed<1, true>(sides, k, R0, stop, q, x1, x2, info)
                    : solve_fixed<1, false>(sides, k, R0, stop, q, x1, x2, info);
    else
      cost = shared ? solve_fixed<3, true>(sides, k, R0, stop, q, x1, x2, info)
                    : solve_fixed<3, false>(sides, k, R0, stop, q, x1, x2, info);
  } else {
    std::vector<std::unique_ptr<ConstrainedUnitResidual>> blocks;  // outlive the problem, which does not own them
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    for (int s = 0; s < 2; ++s) {
      blocks.push_back(std::make_unique<ConstrainedUnitResidual>(*sides[s].readings, *sides[s].partner,
                                                                 sides[s].octupole_mm2, s == 0, k, R0,
                                                                 sides[s].background));
      problem.AddResidualBlock(blocks.back().get(), nullptr, q, shared || s == 0 ? x1 : x2);
    }
    ceres::Solver::Summary summary;
    ceres::Solve(small_problem_options(stop), &problem, &summary);
    cost = summary.final_cost;
    info = Eigen::MatrixXd::Zero(params, params);
    for (size_t b = 0; b < blocks.size(); ++b) {
      const int rows = blocks[b]->num_residuals();
      std::vector<double> res(rows), jq(rows * n), jf(rows * 3);
      double* jac[2] = {jq.data(), jf.data()};
      const double* x[2] = {q, shared || b == 0 ? x1 : x2};
      blocks[b]->Evaluate(x, res.data(), jac);
      Eigen::MatrixXd J = Eigen::MatrixXd::Zero(rows, params);
      J.leftCols(n) =
          Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(jq.data(), rows, n);
      J.middleCols(shared || b == 0 ? n : n + 3, 3) =
          Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>(jf.data(), rows, 3);
      info += J.transpose() * J;
    }
  }
  ConstrainedSolve out;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(info);
  const Eigen::MatrixXd cov = ldlt.solve(Eigen::MatrixXd::Identity(params, params));
  out.q_covariance.topLeftCorner(n, n) = cov.topLeftCorner(n, n);
  out.q = Eigen::Vector3d(q[0], q[1], q[2]);
  out.R0 = R0;
  out.pose = constrained_pose(k, R0, q);
  if (shared) {
    out.field = Eigen::Vector3d(x1[0], x1[1], x1[2]);
    out.g1 = refit_background(p, true, out.pose);
    out.g2 = refit_background(d, false, out.pose);
  } else {
    out.g1 = Eigen::Vector3d(x1[0], x1[1], x1[2]);
    out.g2 = Eigen::Vector3d(x2[0], x2[1], x2[2]);
  }
  out.dof = active - params;
  out.chi2_per_dof = out.dof > 0 ? 2.0 * cost / out.dof : 0.0;
  return out;
}

void JointTracker::test_uniform_field(JointEstimate& e) {
  // Δ = (g1 + E1) − R12 (g2 + E2), zero for a uniform field; its covariance
  // from the rotation's and the backgrounds' (the bias references count as
  // exact): δΔ = R [E2']× δω + δg1 − R δg2, with E2' = g2 + E2.
  const Eigen::Matrix3d& R = e.s2_in_s1.R;
  const Eigen::Vector3d field2 = g2_ + reference_->second;
  const Eigen::Vector3d delta = (g1_ + reference_->first) - R * field2;
  Eigen::Matrix<double, 3, 12> A = Eigen::Matrix<double, 3, 12>::Zero();
  A.block<3, 3>(0, 0) = R * skew(field2);
  A.block<3, 3>(0, 6).setIdentity();
  A.block<3, 3>(0, 9) = -R;
  const Eigen::Matrix3d C = A * e.sigma.covariance * A.transpose();
  e.field_mismatch_uT = delta.norm();
  // One frame alone, and the last kInterferenceWindow frames together: a
  // magnet that stays near shows in their sum long before every single
  // frame exceeds its own quantile.
  const double stat = delta.dot(C.ldlt().solve(delta));
  if (window_size_ == kInterferenceWindow) window_sum_ -= window_[window_next_];
  window_[window_next_] = stat;
  window_sum_ += stat;
  window_next_ = (window_next_ + 1) % kInterferenceWindow;
  window_size_ = std::min(window_size_ + 1, kInterferenceWindow);
  const int dof = 3 * static_cast<int>(window_size_);
  if (stat > chi2_quantile(3, kResidualConfidence) || window_sum_ > chi2_quantile(dof, kWindowConfidence))
    e.quality |= kQualityInterference;
}

}  // namespace magdot::tracking
