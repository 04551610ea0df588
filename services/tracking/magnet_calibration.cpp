#include "tracking/magnet_calibration.h"

#include <ceres/ceres.h>
#include <ceres/normal_prior.h>

#include <array>
#include <tuple>

#include "common/error.h"
#include "tracking/joint_bundle_residual.h"
#include "tracking/magnet_bundle_residual.h"
#include "tracking/sensor_turn_residual.h"

namespace magdot::tracking {
namespace {

// Every frame, or an even thinning to kMaxMagnetFrames.
std::vector<const PairedFrame*> thinned(const std::vector<PairedFrame>& all) {
  std::vector<const PairedFrame*> frames;
  const size_t step = all.size() > kMaxMagnetFrames ? (all.size() + kMaxMagnetFrames - 1) / kMaxMagnetFrames : 1;
  for (size_t i = 0; i < all.size(); i += step) frames.push_back(&all[i]);
  return frames;
}

// A magnet's moment vector m and centre c held near the rig's by their
// tolerances: its size along the rig's direction, its tilt across it, its
// centre in each direction.
void add_magnet_prior(ceres::Problem& problem, const Magnet& rig, Eigen::Vector3d& m, Eigen::Vector3d& c) {
  const Eigen::Vector3d d = rig.moment_dir, a1 = d.unitOrthogonal(), a2 = d.cross(a1);
  Eigen::Matrix3d Am;
  Am.row(0) = d.transpose() / (kMagnetMomentSigma * rig.moment_Am2);
  Am.row(1) = a1.transpose() / (deg2rad(kMagnetTiltSigma_deg) * rig.moment_Am2);
  Am.row(2) = a2.transpose() / (deg2rad(kMagnetTiltSigma_deg) * rig.moment_Am2);
  problem.AddResidualBlock(new ceres::NormalPrior(Am, rig.moment()), nullptr, m.data());
  const Eigen::Matrix3d Ac = Eigen::Matrix3d::Identity() / kMagnetPlacementSigma_mm;
  problem.AddResidualBlock(new ceres::NormalPrior(Ac, rig.position_mm), nullptr, c.data());
}

// The frames' χ²/dof before the fit, from each frame's own.
double chi2_per_dof_of(const std::vector<const PairedFrame*>& frames) {
  double chi2 = 0.0, dof = 0.0;
  for (const PairedFrame* f : frames) chi2 += f->chi2_per_dof * f->dof, dof += f->dof;
  return dof > 0 ? chi2 / dof : 0.0;
}

// Each frame's parameters touch only its own residuals and the magnets: a
// sparse system. A solve that ends unusable (a reading that cannot be
// evaluated, say) is refused rather than its start returned as fitted.
double solve(ceres::Problem& problem) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.max_num_iterations = 50;
  so.function_tolerance = 1e-10;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (!summary.IsSolutionUsable()) fail("", 0, "--fit-magnets", "the magnets' fit failed: " + summary.message);
  return summary.final_cost;
}

}  // namespace

MagnetFit fit_magnets(const Unit& u1, const Unit& u2, const std::vector<PairedFrame>& all, FieldModel field,
                      bool sensor_turns) {
  const std::vector<const PairedFrame*> frames = thinned(all);
  const bool octupole = field == FieldModel::kOctupole;
  // Per frame: ω, t, g1, g2; then both magnets' moments and centres, and
  // with `sensor_turns` each unit's sensors' turns.
  std::vector<std::array<double, 12>> x(frames.size());
  Eigen::Vector3d m1 = u1.magnet.moment(), m2 = u2.magnet.moment();
  Eigen::Vector3d c1 = u1.magnet.position_mm, c2 = u2.magnet.position_mm;
  std::vector<double> w1(3 * u1.sensors_mm.size(), 0.0), w2(3 * u2.sensors_mm.size(), 0.0);
  ceres::Problem problem;
  long active = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    const PairedFrame& f = *frames[i];
    double* p = x[i].data();
    p[0] = p[1] = p[2] = 0.0;
    for (int k = 0; k < 3; ++k) p[3 + k] = f.start.t[k], p[6 + k] = f.g1[k], p[9 + k] = f.g2[k];
    for (const bool prox : {true, false}) {
      const std::vector<WeightedReading>& readings = prox ? f.proximal : f.distal;
      ceres::CostFunction* cost = new MagnetBundleResidual(readings, prox ? u2.magnet : u1.magnet, octupole, prox,
                                                           f.start.R);
      std::vector<double*> blocks = {p, p + 3, p + (prox ? 6 : 9), prox ? m2.data() : m1.data(),
                                     prox ? c2.data() : c1.data()};
      if (sensor_turns) {
        const Unit& u = prox ? u1 : u2;
        cost = new SensorTurnResidual(std::unique_ptr<ceres::CostFunction>(cost), readings, sensor_numbers(u, readings),
                                      static_cast<int>(u.sensors_mm.size()));
        blocks.push_back((prox ? w1 : w2).data());
      }
      problem.AddResidualBlock(cost, nullptr, blocks);
    }
    active += active_axes(f.proximal) + active_axes(f.distal);
  }
  // Each magnet is held near the rig's by its tolerances: a hinge's motion
  // leaves a shift of both centres along its axis unseen, and the moments'
  // size is seen only through the field's shape across the array.
  for (const auto& [u, m, c] : {std::tuple{&u1, &m1, &c1}, std::tuple{&u2, &m2, &c2}})
    add_magnet_prior(problem, u->magnet, *m, *c);
  if (sensor_turns)
    for (std::vector<double>* w : {&w1, &w2}) {
      const int n = static_cast<int>(w->size());
      const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(n, n) / deg2rad(kSensorTurnSigma_deg);
      problem.AddResidualBlock(new ceres::NormalPrior(A, Eigen::VectorXd::Zero(n)), nullptr, w->data());
    }
  // The priors' residuals balance the parameters they hold.
  const double dof = static_cast<double>(active) - 12.0 * static_cast<double>(frames.size());
  MagnetFit out;
  out.frames = static_cast<long>(frames.size());
  out.chi2_per_dof_rig = chi2_per_dof_of(frames);
  const double cost = solve(problem);
  out.chi2_per_dof_fitted = dof > 0 ? 2.0 * cost / dof : 0.0;
  out.proximal = with_magnet(u1.magnet, m1, c1);
  out.distal = with_magnet(u2.magnet, m2, c2);
  if (sensor_turns)
    for (const auto& [w, turns] : {std::pair{&w1, &out.proximal_turns}, std::pair{&w2, &out.distal_turns}})
      for (size_t s = 0; s < w->size(); s += 3) turns->emplace_back((*w)[s], (*w)[s + 1], (*w)[s + 2]);
  return out;
}

JointBundle fit_joint_bundle(const Unit& u1, const Unit& u2, const Magnet& proximal, const Magnet& distal,
                             const JointKinematics& k, const std::vector<PairedFrame>& all,
                             const std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& reference,
                             FieldModel field) {
  const std::vector<const PairedFrame*> frames = thinned(all);
  const bool octupole = field == FieldModel::kOctupole, shared = reference.has_value();
  const int n = constrained_parameters(k), fields = shared ? 1 : 2;
  // Per frame: the joint's parameters under its R0, and the field(s).
  struct FrameState {
    double q[3];
    Eigen::Matrix3d R0;
    std::array<double, 3> f[2];
  };
  std::vector<FrameState> x(frames.size());
  Eigen::Vector3d m1 = proximal.moment(), m2 = distal.moment();
  Eigen::Vector3d c1 = proximal.position_mm, c2 = distal.position_mm;
  JointKinematics::Moves moves = JointKinematics::Moves::Zero();
  ceres::Problem problem;
  long active = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    const PairedFrame& fr = *frames[i];
    FrameState& s = x[i];
    constrained_start(k, fr.start, s.q, s.R0);
    // The field enters linearly: the units' backgrounds (g1 + E1 is E) are
    // a start, not a need.
    const Eigen::Vector3d f1 = shared ? Eigen::Vector3d(fr.g1 + reference->first) : fr.g1;
    for (int c = 0; c < 3; ++c) s.f[0][c] = f1[c], s.f[1][c] = fr.g2[c];
    for (const bool prox : {true, false}) {
      BackgroundModel bg;
      bg.shared = shared;
      if (shared) bg.reference_uT = prox ? reference->first : reference->second;
      problem.AddResidualBlock(new JointBundleResidual(prox ? fr.proximal : fr.distal, prox ? distal : proximal,
                                                       octupole, prox, k, s.R0, bg),
                               nullptr, s.q, s.f[shared || prox ? 0 : 1].data(), prox ? m2.data() : m1.data(),
                               prox ? c2.data() : c1.data(), moves.data());
    }
    active += active_axes(fr.proximal) + active_axes(fr.distal);
  }
  add_magnet_prior(problem, u1.magnet, m1, c1);
  add_magnet_prior(problem, u2.magnet, m2, c2);
  // The priors' twelve residuals balance the magnets' twelve parameters.
  const double dof =
      static_cast<double>(active) - static_cast<double>((n + 3 * fields) * frames.size() + k.moves());
  JointBundle out;
  out.magnets.frames = static_cast<long>(frames.size());
  out.magnets.chi2_per_dof_rig = chi2_per_dof_of(frames);
  const double cost = solve(problem);
  out.magnets.chi2_per_dof_fitted = dof > 0 ? 2.0 * cost / dof : 0.0;
  out.magnets.proximal = with_magnet(proximal, m1, c1);
  out.magnets.distal = with_magnet(distal, m2, c2);
  out.model = k.moved(moves);
  return out;
}

}  // namespace magdot::tracking
