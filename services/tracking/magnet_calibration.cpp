#include "tracking/magnet_calibration.h"

#include <ceres/ceres.h>
#include <ceres/normal_prior.h>

#include <array>
#include <tuple>

#include "tracking/magnet_bundle_residual.h"

namespace magdot::tracking {
MagnetFit fit_magnets(const Unit& u1, const Unit& u2, const std::vector<PairedFrame>& all, FieldModel field) {
  std::vector<const PairedFrame*> frames;
  const size_t step = all.size() > kMaxMagnetFrames ? (all.size() + kMaxMagnetFrames - 1) / kMaxMagnetFrames : 1;
  for (size_t i = 0; i < all.size(); i += step) frames.push_back(&all[i]);
  const bool octupole = field == FieldModel::kOctupole;
  // Per frame: ω, t, g1, g2; then both magnets' moments and centres.
  std::vector<std::array<double, 12>> x(frames.size());
  Eigen::Vector3d m1 = u1.magnet.moment(), m2 = u2.magnet.moment();
  Eigen::Vector3d c1 = u1.magnet.position_mm, c2 = u2.magnet.position_mm;
  ceres::Problem problem;
  long active = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    const PairedFrame& f = *frames[i];
    double* p = x[i].data();
    p[0] = p[1] = p[2] = 0.0;
    for (int k = 0; k < 3; ++k) p[3 + k] = f.start.t[k], p[6 + k] = f.g1[k], p[9 + k] = f.g2[k];
    problem.AddResidualBlock(new MagnetBundleResidual(f.proximal, u2.magnet, octupole, true, f.start.R), nullptr, p,
                             p + 3, p + 6, m2.data(), c2.data());
    problem.AddResidualBlock(new MagnetBundleResidual(f.distal, u1.magnet, octupole, false, f.start.R), nullptr, p,
                             p + 3, p + 9, m1.data(), c1.data());
    active += active_axes(f.proximal) + active_axes(f.distal);
  }
  // Each magnet is held near the rig's by its tolerances: a hinge's motion
  // leaves a shift of both centres along its axis unseen, and the moments'
  // size is seen only through the field's shape across the array.
  for (const auto& [u, m, c] : {std::tuple{&u1, &m1, &c1}, std::tuple{&u2, &m2, &c2}}) {
    const Eigen::Vector3d d = u->magnet.moment_dir, a1 = d.unitOrthogonal(), a2 = d.cross(a1);
    Eigen::Matrix3d Am;
    Am.row(0) = d.transpose() / (kMagnetMomentSigma * u->magnet.moment_Am2);
    Am.row(1) = a1.transpose() / (deg2rad(kMagnetTiltSigma_deg) * u->magnet.moment_Am2);
    Am.row(2) = a2.transpose() / (deg2rad(kMagnetTiltSigma_deg) * u->magnet.moment_Am2);
    problem.AddResidualBlock(new ceres::NormalPrior(Am, u->magnet.moment()), nullptr, m->data());
    const Eigen::Matrix3d Ac = Eigen::Matrix3d::Identity() / kMagnetPlacementSigma_mm;
    problem.AddResidualBlock(new ceres::NormalPrior(Ac, u->magnet.position_mm), nullptr, c->data());
  }
  // The priors' twelve residuals balance the magnets' twelve parameters.
  const double dof = static_cast<double>(active) - 12.0 * static_cast<double>(frames.size());
  MagnetFit out;
  out.frames = static_cast<long>(frames.size());
  double chi2_rig = 0.0, dof_rig = 0.0;
  for (const PairedFrame* f : frames) chi2_rig += f->chi2_per_dof * f->dof, dof_rig += f->dof;
  out.chi2_per_dof_rig = dof_rig > 0 ? chi2_rig / dof_rig : 0.0;
  ceres::Solver::Options so;
  // Each frame's parameters touch only its own residuals and the two
  // moments: a sparse system.
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.max_num_iterations = 50;
  so.function_tolerance = 1e-10;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  out.chi2_per_dof_fitted = dof > 0 ? 2.0 * summary.final_cost / dof : 0.0;
  out.proximal = with_magnet(u1.magnet, m1, c1);
  out.distal = with_magnet(u2.magnet, m2, c2);
  return out;
}

}  // namespace magdot::tracking
