#include "tracking/joint_tracker.h"

#include <ceres/ceres.h>

#include "tracking/joint_model.h"
#include "tracking/paper_angles.h"
#include "tracking/solver_options.h"
#include "tracking/unit_residual.h"

namespace magdot::tracking {
namespace {

// A frame is flagged when its χ² lies beyond what noise alone gives in one
// frame of a thousand.
constexpr double kResidualConfidence = 0.999;
// Frames in the sliding sum of the uniform-field test.
constexpr size_t kInterferenceWindow = 16;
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

void JointTracker::set_background_reference(const Eigen::Vector3d& proximal_uT, const Eigen::Vector3d& distal_uT) {
  reference_ = std::make_pair(proximal_uT, distal_uT);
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
  e.angles = joint_angles(joint_, e.s2_in_s1.R);
  e.sigma = joint_angle_crlb(u1_, u2_, joint_, e.s2_in_s1, model_);
  if (reference_) test_uniform_field(e);
  return e;
}

std::optional<JointEstimate> JointTracker::paper_update(const std::vector<WeightedReading>& p,
                                                        const std::vector<WeightedReading>& d, JointEstimate& e) {
  const auto pose = initial_pose(p, d, e);
  if (!pose) return std::nullopt;
  e.s2_in_s1 = *pose;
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
  double w[3] = {0, 0, 0};
  double t[3] = {from.t.x(), from.t.y(), from.t.z()};
  double g1[3] = {g1_0.x(), g1_0.y(), g1_0.z()}, g2[3] = {g2_0.x(), g2_0.y(), g2_0.z()};
  ceres::Problem problem;
  int active = 0;
  for (const auto* side : {&p, &d}) {
    const bool prox = side == &p;
    for (const auto& r : *side) active += (r.inv_sigma.array() > 0).count();
    const Magnet& partner = prox ? u2_.magnet : u1_.magnet;
    const double octupole = options_.field == FieldModel::kOctupole ? partner.octupole_mm2() : 0.0;
    problem.AddResidualBlock(new UnitResidual(*side, partner, octupole, prox, from.R), nullptr, w, t,
                             prox ? g1 : g2);
  }
  if (active < 18) return std::nullopt;
  ceres::Solver::Options so = small_problem_options(options_.max_iterations);
  // Warm starts are within a frame's motion: a few steps reach the noise
  // floor, and tighter tolerances only spend time.
  so.function_tolerance = 1e-8;
  so.parameter_tolerance = 1e-8;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  const int dof = active - 12;
  return PoseSolve{{from.R * rot_vec(Eigen::Vector3d(w[0], w[1], w[2])), Eigen::Vector3d(t[0], t[1], t[2])},
                   Eigen::Vector3d(g1[0], g1[1], g1[2]), Eigen::Vector3d(g2[0], g2[1], g2[2]),
                   dof > 0 ? 2.0 * summary.final_cost / dof : 0.0, dof};
}

std::optional<JointTracker::PoseSolve> JointTracker::solve_with_restart(const std::vector<WeightedReading>& p,
                                                                        const std::vector<WeightedReading>& d,
                                                                        const Pose& start, JointEstimate& e) {
  std::optional<PoseSolve> best = solve_pose(p, d, start, g1_, g2_);
  if (!best) return std::nullopt;
  // A lost track (χ² beyond the noise) is started once more from the two
  // localisations, and the better of the two kept.
  if (best->chi2_per_dof > options_.lost_chi2_per_dof && previous_) {
    loc1_.reset();
    loc2_.reset();
    if (const auto again = initial_pose(p, d, e)) {
      e.quality |= kQualityRestarted;
      const auto retry = solve_pose(p, d, *again, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
      if (retry && retry->chi2_per_dof < best->chi2_per_dof) best = retry;
    }
  }
  return best;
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
  window_.push_back(stat);
  window_sum_ += stat;
  if (window_.size() > kInterferenceWindow) {
    window_sum_ -= window_.front();
    window_.pop_front();
  }
  const int dof = 3 * static_cast<int>(window_.size());
  if (stat > chi2_quantile(3, kResidualConfidence) || window_sum_ > chi2_quantile(dof, kWindowConfidence))
    e.quality |= kQualityInterference;
}

}  // namespace magdot::tracking
