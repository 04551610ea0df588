#include "tracking/localizer.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "common/physics/dipole_field.h"
#include "common/physics/multipole_field.h"
#include "tracking/magnet_residual.h"
#include "tracking/solver_options.h"

namespace magdot::tracking {

using physics::DipoleField;
using physics::MultipoleField;

namespace {

constexpr size_t kGlobalCandidates = 4;
// A partner magnet further than this from the unit is no solution.
constexpr double kPlausibleRange_mm = 300.0;

}  // namespace

std::vector<WeightedReading> weigh_readings(const Unit& unit, const UnitFrame& calibrated) {
  std::vector<WeightedReading> out;
  out.reserve(calibrated.readings.size());
  for (const auto& r : calibrated.readings) {
    WeightedReading w{unit.sensors_mm[r.sensor], r.b_uT, Eigen::Vector3d::Zero()};
    const double inv = r.sigma_uT > 0 ? 1.0 / r.sigma_uT : 0.0;
    for (int a = 0; a < 3; ++a) w.inv_sigma[a] = (r.clipped_axes >> a) & 1u ? 0.0 : inv;
    out.push_back(w);
  }
  return out;
}

double chi2_quantile(int dof, double p) {
  // The normal quantile by Abramowitz & Stegun 26.2.23 (error below 4.5e-4).
  const double q = std::sqrt(-2.0 * std::log(1.0 - p));
  const double z = q - (2.515517 + 0.802853 * q + 0.010328 * q * q) /
                           (1.0 + 1.432788 * q + 0.189269 * q * q + 0.001308 * q * q * q);
  const double k = dof, a = 2.0 / (9.0 * k);
  const double c = 1.0 - a + z * std::sqrt(a);
  return k * c * c * c;
}

MagnetLocalizer::MagnetLocalizer(const Magnet& partner, LocalizerOptions options)
    : magnet_(partner), opt_(options) {}

std::vector<MagnetEstimate> MagnetLocalizer::global_start(const std::vector<WeightedReading>& readings) const {
  // At a fixed position the field is linear in the moment and the background:
  // solve those by weighted least squares on a grid. With the moment's size
  // known, each point is scored with the moment scaled to it (a free moment
  // close to one sensor could otherwise explain that sensor's noise alone).
  const int n = static_cast<int>(readings.size()) * 3;
  Eigen::MatrixXd A(n, 6);
  Eigen::VectorXd y(n);
  std::vector<Eigen::Matrix3d> Jm(readings.size());
  std::vector<MagnetEstimate> best;
  // A 15 mm grid: Levenberg–Marquardt converges from anywhere within a cell.
  constexpr double kStep = 15.0;
  for (double x = -90; x <= 90; x += kStep)
    for (double yy = -45; yy <= 135; yy += kStep)
      for (double z = -75; z <= 90; z += kStep) {
        const Eigen::Vector3d p(x, yy, z);
        bool near = false;
        for (const auto& r : readings) near |= (r.sensor_mm - p).norm() < 12.0;
        if (near) continue;
        for (size_t i = 0; i < readings.size(); ++i) {
          DipoleField::field(p, Eigen::Vector3d::Zero(), readings[i].sensor_mm, nullptr, &Jm[i]);
          const auto W = readings[i].inv_sigma.asDiagonal();
          A.block<3, 3>(3 * i, 0) = W * Jm[i];
          A.block<3, 3>(3 * i, 3) = W * Eigen::Matrix3d::Identity();
          y.segment<3>(3 * i) = W * readings[i].b_uT;
        }
        // Normal equations: six unknowns, well conditioned at a sensor's distance.
        const Eigen::Matrix<double, 6, 6> AtA = A.transpose() * A;
        const Eigen::Matrix<double, 6, 1> sol = AtA.ldlt().solve(A.transpose() * y);
        const double size = sol.head<3>().norm();
        if (!(size > 1e-9)) continue;
        MagnetEstimate e;
        e.position_mm = p;
        e.moment_dir = sol.head<3>() / size;
        e.moment_Am2 = opt_.moment == Moment::kFixed ? magnet_.moment_Am2 : size;
        e.background_uT = sol.tail<3>();
        if (opt_.moment == Moment::kFixed) {
          // The background that best fits the scaled moment, axis by axis.
          Eigen::Vector3d num = Eigen::Vector3d::Zero(), den = Eigen::Vector3d::Zero();
          for (size_t i = 0; i < readings.size(); ++i) {
            const Eigen::Vector3d w2 = readings[i].inv_sigma.cwiseAbs2();
            num += w2.cwiseProduct(readings[i].b_uT - Jm[i] * (e.moment_dir * e.moment_Am2));
            den += w2;
          }
          e.background_uT = num.cwiseQuotient(den.cwiseMax(1e-300));
        }
        e.chi2 = 0;
        for (size_t i = 0; i < readings.size(); ++i)
          e.chi2 += (Jm[i] * (e.moment_dir * e.moment_Am2) + e.background_uT - readings[i].b_uT)
                        .cwiseProduct(readings[i].inv_sigma)
                        .squaredNorm();
        e.global_start = true;
        // Keep the few best points, in order.
        auto at = std::upper_bound(best.begin(), best.end(), e.chi2,
                                   [](double c, const MagnetEstimate& m) { return c < m.chi2; });
        if (best.size() < kGlobalCandidates || at != best.end()) {
          best.insert(at, e);
          if (best.size() > kGlobalCandidates) best.pop_back();
        }
      }
  return best;
}

MagnetEstimate MagnetLocalizer::global_solve(const std::vector<WeightedReading>& readings) const {
  // Refine each candidate; keep the best fit that stays in front of the unit.
  MagnetEstimate best;
  best.chi2 = std::numeric_limits<double>::infinity();
  for (const auto& c : global_start(readings)) {
    const MagnetEstimate e = refine(readings, c);
    if (e.position_mm.norm() < kPlausibleRange_mm && e.chi2 < best.chi2) best = e;
  }
  best.global_start = true;
  return best;
}

MagnetEstimate MagnetLocalizer::refine(const std::vector<WeightedReading>& readings,
                                       const MagnetEstimate& start) const {
  double p[3], u[3], g[3];
  Eigen::Map<Eigen::Vector3d>{p} = start.position_mm;
  Eigen::Map<Eigen::Vector3d>{g} = start.background_uT;
  const double scale = opt_.moment == Moment::kFixed ? magnet_.moment_Am2 : 1.0;
  const double start_size = start.moment_Am2 > 0 ? start.moment_Am2 : magnet_.moment_Am2;
  Eigen::Map<Eigen::Vector3d>{u} =
      opt_.moment == Moment::kFixed ? start.moment_dir : Eigen::Vector3d(start.moment_dir * start_size);
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  problem.AddResidualBlock(new MagnetResidual(readings, scale, octupole()), nullptr, p, u, g);
  if (opt_.moment == Moment::kFixed) problem.SetManifold(u, new ceres::SphereManifold<3>());
  const ceres::Solver::Options so = small_problem_options(opt_.max_iterations);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);

  MagnetEstimate e;
  e.position_mm = Eigen::Map<Eigen::Vector3d>{p};
  const Eigen::Vector3d m = Eigen::Map<Eigen::Vector3d>{u} * scale;
  e.moment_Am2 = m.norm();
  e.moment_dir = m / e.moment_Am2;
  e.background_uT = Eigen::Map<Eigen::Vector3d>{g};
  e.iterations = static_cast<int>(summary.iterations.size());
  e.global_start = start.global_start;
  // Covariance of position and moment from the Gauss-Newton information.
  const int n = static_cast<int>(readings.size());
  Eigen::MatrixXd J(3 * n, 9);
  double sq = 0;
  int active = 0;
  e.chi2 = 0;
  for (int i = 0; i < n; ++i) {
    Eigen::Matrix3d Jp, Jm;
    const Eigen::Vector3d b = MultipoleField::field(e.position_mm, m, readings[i].sensor_mm, octupole(), &Jp, &Jm);
    const Eigen::Vector3d res = b + e.background_uT - readings[i].b_uT;
    const auto W = readings[i].inv_sigma.asDiagonal();
    J.block<3, 3>(3 * i, 0) = W * Jp;
    J.block<3, 3>(3 * i, 3) = W * Jm;
    J.block<3, 3>(3 * i, 6) = W * Eigen::Matrix3d::Identity();
    e.chi2 += res.cwiseProduct(readings[i].inv_sigma).squaredNorm();
    for (int a = 0; a < 3; ++a)
      if (readings[i].inv_sigma[a] > 0) sq += res[a] * res[a], ++active;
  }
  e.residual_uT = active ? std::sqrt(sq / active) : 0.0;
  e.dof = active - (opt_.moment == Moment::kFixed ? 8 : 9);
  // 9 × 9 and positive definite whenever the fit is determined (LDLT, not a QR).
  const Eigen::Matrix<double, 9, 9> info = J.transpose() * J;
  const Eigen::Matrix<double, 9, 9> cov = info.ldlt().solve(Eigen::Matrix<double, 9, 9>::Identity());
  e.position_cov_mm2 = cov.block<3, 3>(0, 0);
  // The direction's covariance is the moment's, projected off its own axis.
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - e.moment_dir * e.moment_dir.transpose();
  e.direction_cov = P * cov.block<3, 3>(3, 3) * P / (e.moment_Am2 * e.moment_Am2);
  return e;
}

std::optional<MagnetEstimate> MagnetLocalizer::solve(const std::vector<WeightedReading>& readings) {
  if (active_axes(readings) < 12) return std::nullopt;
  MagnetEstimate e;
  if (previous_) {
    e = refine(readings, *previous_);
    e.global_start = false;
    if (e.dof > 0 && e.chi2 / e.dof > opt_.lost_chi2_per_dof) e = global_solve(readings);
  } else {
    e = global_solve(readings);
  }
  if (!std::isfinite(e.chi2)) return std::nullopt;
  previous_ = e;
  return e;
}

}  // namespace magdot::tracking
