#include "tracking/localizer.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "common/physics/dipole_field.h"
#include "common/physics/multipole_field.h"
#include "tracking/levenberg_marquardt.h"
#include "tracking/magnet_problem.h"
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

void weigh_readings(const Unit& unit, const UnitFrame& calibrated, std::vector<WeightedReading>& out) {
  out.resize(calibrated.readings.size());
  for (size_t i = 0; i < out.size(); ++i) {
    const SensorReading& r = calibrated.readings[i];
    WeightedReading& w = out[i];
    w.sensor_mm = unit.sensors_mm[r.sensor];
    w.b_uT = r.b_uT;
    const double inv = r.sigma_uT > 0 ? 1.0 / r.sigma_uT : 0.0;
    for (int a = 0; a < 3; ++a) w.inv_sigma[a] = (r.clipped_axes >> a) & 1u ? 0.0 : inv;
  }
}

std::vector<WeightedReading> weigh_readings(const Unit& unit, const UnitFrame& calibrated) {
  std::vector<WeightedReading> out;
  weigh_readings(unit, calibrated, out);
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
    const MagnetEstimate e = refine(readings, c, FrameSolver::kCeres);
    if (e.position_mm.norm() < kPlausibleRange_mm && e.chi2 < best.chi2) best = e;
  }
  best.global_start = true;
  return best;
}

namespace {

// The estimate of a solved problem: χ², the residual, and the covariance
// from the solve's own information H at the solution (position, the
// moment's parameters, background).
template <bool kFixedMoment>
void finish_estimate(const std::vector<WeightedReading>& readings, const MagnetProblem<kFixedMoment>& problem,
                     const typename MagnetProblem<kFixedMoment>::Matrix& H, double scale, double octupole,
                     MagnetEstimate& e) {
  using Problem = MagnetProblem<kFixedMoment>;
  e.position_mm = problem.position();
  const Eigen::Vector3d m = problem.moment() * scale;
  e.moment_Am2 = m.norm();
  e.moment_dir = m / e.moment_Am2;
  e.background_uT = problem.background();
  double sq = 0;
  int active = 0;
  e.chi2 = 0;
  for (const WeightedReading& r : readings) {
    const Eigen::Vector3d res =
        weighted_magnet_residual(r, e.position_mm, m, octupole, e.background_uT, nullptr, nullptr);
    e.chi2 += res.squaredNorm();
    for (int a = 0; a < 3; ++a)
      if (r.inv_sigma[a] > 0) sq += res[a] * res[a] / (r.inv_sigma[a] * r.inv_sigma[a]), ++active;
  }
  e.residual_uT = active ? std::sqrt(sq / active) : 0.0;
  e.dof = active - Problem::kParams;
  // Positive definite whenever the fit is determined (LDLT, not a QR).
  const typename Problem::Matrix cov = H.ldlt().solve(Problem::Matrix::Identity());
  e.position_cov_mm2 = cov.template topLeftCorner<3, 3>();
  if constexpr (kFixedMoment) {
    // The direction moves in the tangent plane: B δ, B its basis.
    const Eigen::Matrix<double, 3, 2> B = problem.tangent_basis(e.moment_dir);
    e.direction_cov = B * cov.template block<2, 2>(3, 3) * B.transpose();
  } else {
    // The moment's covariance, projected off its own axis.
    const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - e.moment_dir * e.moment_dir.transpose();
    e.direction_cov = P * cov.template block<3, 3>(3, 3) * P / (e.moment_Am2 * e.moment_Am2);
  }
}

template <bool kFixedMoment>
MagnetEstimate refine_as(const std::vector<WeightedReading>& readings, const MagnetEstimate& start, double scale,
                         double octupole, FrameSolver solver, const LocalizerOptions& o) {
  using Problem = MagnetProblem<kFixedMoment>;
  const double start_size = start.moment_Am2 > 0 ? start.moment_Am2 : scale;
  Problem problem(readings, scale, octupole, start.position_mm, kFixedMoment ? start.moment_dir : Eigen::Vector3d(start.moment_dir * start_size),
                  start.background_uT);
  MagnetEstimate e;
  typename Problem::Matrix H;
  const StopRules stop{o.max_iterations, o.localisation_function_tolerance, o.parameter_tolerance};
  if (solver == FrameSolver::kFixedSize) {
    e.iterations = levenberg_marquardt<Problem::kParams>(problem, lm_options(stop), &H).iterations;
  } else {
    double p[3], u[3], g[3];
    Eigen::Map<Eigen::Vector3d>{p} = problem.position();
    Eigen::Map<Eigen::Vector3d>{u} = problem.moment();
    Eigen::Map<Eigen::Vector3d>{g} = problem.background();
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
    ceres::Problem cp(po);
    cp.AddResidualBlock(new MagnetResidual(readings, scale, octupole), nullptr, p, u, g);
    if (kFixedMoment) cp.SetManifold(u, new ceres::SphereManifold<3>());
    ceres::Solver::Summary summary;
    ceres::Solve(small_problem_options(stop), &cp, &summary);
    e.iterations = static_cast<int>(summary.iterations.size());
    problem.set_state(Eigen::Map<Eigen::Vector3d>{p}, Eigen::Map<Eigen::Vector3d>{u}, Eigen::Map<Eigen::Vector3d>{g});
    typename Problem::Vector grad;
    problem.linearize(H, grad);
  }
  finish_estimate(readings, problem, H, scale, octupole, e);
  e.global_start = start.global_start;
  return e;
}

}  // namespace

MagnetEstimate MagnetLocalizer::refine(const std::vector<WeightedReading>& readings, const MagnetEstimate& start,
                                       FrameSolver solver) const {
  if (opt_.moment == Moment::kFixed)
    return refine_as<true>(readings, start, magnet_.moment_Am2, octupole(), solver, opt_);
  return refine_as<false>(readings, start, 1.0, octupole(), solver, opt_);
}

std::optional<MagnetEstimate> MagnetLocalizer::solve(const std::vector<WeightedReading>& readings) {
  if (active_axes(readings) < 12) return std::nullopt;
  MagnetEstimate e;
  if (previous_) {
    e = refine(readings, *previous_, opt_.frame_solver);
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
