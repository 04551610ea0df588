#include "calibration/joint_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <tuple>

#include "common/error.h"
#include "common/geometry.h"
#include "common/nelder_mead.h"

namespace magdot::calibration {
namespace {

// Weight of the hinge's gauge row: the point on the axis nearest the
// nominal centre (1/mm², far above any frame's).
constexpr double kGaugeWeight = 1e8;

struct CentreSolve {
  Eigen::Vector3d c1, c2;
  Eigen::Matrix<double, 6, 6> covariance;
  double rms_mm, chi2, dof;
  // −2 log of the poses' likelihood: χ² plus the log-determinants of the
  // residuals' covariances, which move with c2 too.
  double nll;
};

// c1 − R_i c2 = t_i in every frame, each weighted by the inverse covariance
// of its residual (rotation and translation, linearised at c2); for a hinge
// one more row fixes the point along the axis. Two passes: the weights
// need c2.
CentreSolve solve_centres(const std::vector<PoseSample>& poses, const Eigen::Vector3d* axis,
                          const Eigen::Vector3d& nominal_c1) {
  Eigen::Vector3d c2 = Eigen::Vector3d::Zero();
  CentreSolve out{};
  for (int pass = 0; pass < 3; ++pass) {
    Eigen::Matrix<double, 6, 6> h = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    std::vector<Eigen::Matrix3d> weights;
    for (const auto& p : poses) {
      Eigen::Matrix<double, 3, 6> a;
      a << Eigen::Matrix3d::Identity(), -p.s2_in_s1.R;
      Eigen::Matrix3d w = Eigen::Matrix3d::Identity();
      if (pass > 0) {
        Eigen::Matrix<double, 3, 6> d;  // δr = R [c2]× δω − δt
        d << p.s2_in_s1.R * skew(c2), -Eigen::Matrix3d::Identity();
        w = (d * p.covariance * d.transpose()).inverse();
      }
      weights.push_back(w);
      h += a.transpose() * w * a;
      b += a.transpose() * w * p.s2_in_s1.t;
    }
    if (axis) {
      Eigen::Matrix<double, 1, 6> g = Eigen::Matrix<double, 1, 6>::Zero();
      g.head<3>() = axis->transpose();
      h += kGaugeWeight * g.transpose() * g;
      b += kGaugeWeight * g.transpose() * axis->dot(nominal_c1);
    }
    const Eigen::Matrix<double, 6, 1> x = h.ldlt().solve(b);
    out.c1 = x.head<3>();
    out.c2 = c2 = x.tail<3>();
    double chi2 = 0, sum2 = 0, log_det = 0;
    for (size_t i = 0; i < poses.size(); ++i) {
      const Eigen::Vector3d r = out.c1 - poses[i].s2_in_s1.R * out.c2 - poses[i].s2_in_s1.t;
      chi2 += r.dot(weights[i] * r);
      sum2 += r.squaredNorm();
      log_det -= std::log(weights[i].determinant());
    }
    out.nll = chi2 + log_det;
    out.rms_mm = std::sqrt(sum2 / static_cast<double>(poses.size()));
    out.chi2 = chi2;
    // Scaled by χ²/dof where the poses scatter more than their covariance says.
    out.dof = 3.0 * static_cast<double>(poses.size()) - (axis ? 5.0 : 6.0);
    out.covariance = h.inverse() * (pass > 0 ? std::max(1.0, chi2 / out.dof) : 1.0);
  }
  return out;
}

// The hinge's poses with each rotation turned back by its skin turn
// s α / (1 + s) about the axis, α its angle from the model's zero: what
// the bone's arc, θ = α / (1 + s), gives (JointKinematics::hinge_pose).
std::vector<PoseSample> on_the_arc(const std::vector<PoseSample>& poses, const std::vector<double>& alpha,
                                   const Eigen::Vector3d& axis, double skin_turn) {
  std::vector<PoseSample> out = poses;
  for (size_t i = 0; i < out.size(); ++i)
    out[i].s2_in_s1.R = Eigen::AngleAxisd(-skin_turn * alpha[i] / (1.0 + skin_turn), axis).toRotationMatrix() *
                        out[i].s2_in_s1.R;
  return out;
}

// The skin turn that fits the hinge's poses best (the centres' solve of the
// highest likelihood: golden section over ±kMaxSkinTurn), and its σ from
// the likelihood's curvature there, scaled as the centres' covariance is.
constexpr double kSkinTurnTolerance = 1e-5;
std::pair<double, double> fit_skin_turn(const std::vector<PoseSample>& poses, const std::vector<double>& alpha,
                                        const Eigen::Vector3d& axis, const Eigen::Vector3d& nominal_c1) {
  auto nll = [&](double s) { return solve_centres(on_the_arc(poses, alpha, axis, s), &axis, nominal_c1).nll; };
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double lo = -kMaxSkinTurn, hi = kMaxSkinTurn;
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo), f1 = nll(x1), f2 = nll(x2);
  while (hi - lo > kSkinTurnTolerance) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = nll(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = nll(x2);
    }
  }
  const double s = (lo + hi) / 2.0, h = 1e-3;
  const CentreSolve at = solve_centres(on_the_arc(poses, alpha, axis, s), &axis, nominal_c1);
  const double curvature = (nll(s + h) + nll(s - h) - 2.0 * at.nll) / (h * h);  // d²(−2 log L)/ds² = 2 / σ²
  const double sigma = curvature > 0 ? std::sqrt(2.0 / curvature * std::max(1.0, at.chi2 / at.dof))
                                     : std::numeric_limits<double>::infinity();
  return {s, sigma};
}

// A ball joint's poses with each rotation taken back to its bone's under
// the skin turn of `k` (JointKinematics::ball_bone).
std::vector<PoseSample> on_the_bone(const std::vector<PoseSample>& poses, const JointKinematics& k) {
  std::vector<PoseSample> out = poses;
  for (auto& p : out) p.s2_in_s1.R = k.ball_bone(p.s2_in_s1.R);
  return out;
}

// `k` with the skin turn whose vector (turn per radian of θ times its
// axis, in S2) is `turn`.
JointKinematics with_ball_skin_turn(JointKinematics k, const Eigen::Vector3d& turn) {
  k.skin_turn = turn.norm();
  if (k.skin_turn > 0.0) k.skin_axis_s2 = turn / k.skin_turn;
  return k;
}

// A ball joint's skin turn, about an axis across its limb (a turn about the
// limb's own axis is its twist, which the model solves in every frame): the
// centres' solve of the highest likelihood over its two components
// (Nelder–Mead from none), and their covariance from the likelihood's
// curvature there, scaled as the centres' covariance is.
struct BallSkinTurn {
  Eigen::Vector3d turn;    // per radian of θ, times its axis, in S2
  Eigen::Matrix2d covariance;
  Eigen::Matrix<double, 3, 2> across;  // the components' directions
};
constexpr double kBallSkinStep = 0.02, kBallSkinTolerance = 1e-4, kBallSkinCurvatureStep = 2e-3;
constexpr int kBallSkinEvaluations = 300;
BallSkinTurn fit_ball_skin_turn(const std::vector<PoseSample>& poses, const JointKinematics& k,
                                const Eigen::Vector3d& nominal_c1) {
  BallSkinTurn out;
  out.across = k.across_limb();
  auto solve = [&](const Eigen::Vector2d& x) {
    return solve_centres(on_the_bone(poses, with_ball_skin_turn(k, out.across * x)), nullptr, nominal_c1);
  };
  auto nll = [&](const Eigen::Vector2d& x) {
    return x.norm() > kMaxSkinTurn ? std::numeric_limits<double>::infinity() : solve(x).nll;
  };
  const SimplexResult<2> r = nelder_mead<2>(nll, Eigen::Vector2d::Zero(), Eigen::Vector2d::Constant(kBallSkinStep),
                                            kBallSkinTolerance, kBallSkinEvaluations);
  const CentreSolve at = solve(r.x);
  const double h = kBallSkinCurvatureStep;
  Eigen::Matrix2d H;  // d²(−2 log L)/dx² = 2 C⁻¹
  for (int i = 0; i < 2; ++i)
    for (int j = i; j < 2; ++j) {
      const Eigen::Vector2d ei = h * Eigen::Vector2d::Unit(i), ej = h * Eigen::Vector2d::Unit(j);
      H(i, j) = H(j, i) =
          (solve(r.x + ei + ej).nll - solve(r.x + ei - ej).nll - solve(r.x - ei + ej).nll + solve(r.x - ei - ej).nll) /
          (4.0 * h * h);
    }
  out.turn = out.across * r.x;
  // A likelihood not curved up both ways there resolves no turn.
  const bool curved = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(H).eigenvalues().minCoeff() > 0.0;
  out.covariance = curved ? Eigen::Matrix2d(2.0 * H.inverse() * std::max(1.0, at.chi2 / at.dof))
                          : Eigen::Matrix2d::Identity() * std::numeric_limits<double>::infinity();
  return out;
}

double worst_sigma(const Eigen::Matrix3d& c) {
  return std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(c).eigenvalues().maxCoeff()));
}

}  // namespace

void check_joint_frames(const Joint& joint, size_t frames, const std::string& source) {
  if (static_cast<long>(frames) < kMinJointFrames)
    fail(source, 0, "--joint", "joint '" + joint.id + "': " + std::to_string(frames) +
                                   " solved frames in the window, at least " + std::to_string(kMinJointFrames) +
                                   " needed");
}

JointFit fit_joint_kinematics(const Joint& joint, const JointGeometry& nominal, const std::vector<PoseSample>& poses,
                              const std::string& source) {
  const std::string who = "joint '" + joint.id + "'";
  check_joint_frames(joint, poses.size(), source);
  JointFit fit;
  JointKinematics& m = fit.model;
  m.dof = joint.dof;
  m.frames = static_cast<long>(poses.size());
  // The rotations about their mean, as rotation vectors in S1: for a hinge
  // all along its axis.
  std::vector<Eigen::Matrix3d> Rs;
  for (const auto& p : poses) Rs.push_back(p.s2_in_s1.R);
  const Eigen::Matrix3d mean = mean_rotation(Rs);
  std::vector<Eigen::Vector3d> w;
  Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
  for (const auto& R : Rs) {
    w.push_back(rot_log(R * mean.transpose()));
    spread += w.back() * w.back().transpose();
  }
  spread /= static_cast<double>(w.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(spread);  // ascending
  const Eigen::Vector3d nominal_c1 = nominal.centre();
  char buf[256];
  if (joint.dof == 1) {
    Eigen::Vector3d a = eig.eigenvectors().col(2);
    if (a.z() < 0) a = -a;  // SPEC §2: θ turns about +z of S1
    double lo = 1e9, hi = -1e9, sum2_along = 0, sum2_perp = 0, offset = 0;
    for (size_t i = 0; i < w.size(); ++i) {
      const double along = w[i].dot(a);
      lo = std::min(lo, along);
      hi = std::max(hi, along);
      sum2_along += along * along;
      sum2_perp += (w[i] - along * a).squaredNorm();
      offset += wrap_deg(hinge_angle_deg(Rs[i]) - rad2deg(along));
    }
    fit.range_deg = rad2deg(hi - lo);
    if (fit.range_deg < kMinHingeRange_deg) {
      std::snprintf(buf, sizeof buf, "%s: the hinge turned through %.1f° only, at least %.0f° needed to find its axis",
                    who.c_str(), fit.range_deg, kMinHingeRange_deg);
      fail(source, 0, "--joint", buf);
    }
    const double n = static_cast<double>(w.size());
    m.axis_s1 = a;
    // Each perpendicular component's scatter over the turn's RMS, per frame.
    m.sigma_axis_deg = rad2deg(std::sqrt(sum2_perp / (2.0 * (n - 1))) / std::sqrt(sum2_along));
    // The model's angle is SPEC §2's θ on average over the motion.
    m.zero_R = Eigen::AngleAxisd(-deg2rad(offset / n), a).toRotationMatrix() * mean;
    std::vector<double> alpha;
    for (const auto& R : Rs) alpha.push_back(rot_log(R * m.zero_R.transpose()).dot(a));
    // Kept only where the motion resolves it: a short arc is nearly a
    // straight line, whose radius (the centre) and rate (the skin turn)
    // trade off, and the free solve's own small biases then decide it.
    if (fit.range_deg >= kMinSkinTurnRange_deg) {
      std::tie(fit.skin_turn, fit.sigma_skin_turn) = fit_skin_turn(poses, alpha, a, nominal_c1);
      if (std::abs(fit.skin_turn) >= kSkinTurnSignificance * fit.sigma_skin_turn) {
        m.skin_turn = fit.skin_turn;
        m.sigma_skin_turn = fit.sigma_skin_turn;
      }
    }
    const CentreSolve c = solve_centres(on_the_arc(poses, alpha, a, m.skin_turn), &a, nominal_c1);
    m.centre_s1_mm = c.c1;
    m.centre_s2_mm = c.c2;
    m.rms_mm = c.rms_mm;
    m.sigma_centre_mm = worst_sigma(c.covariance.topLeftCorner<3, 3>());
    place_against_nominal(fit, nominal);
  } else {
    fit.range_deg = rad2deg(std::sqrt(std::max(0.0, eig.eigenvalues()(2))));
    fit.second_range_deg = rad2deg(std::sqrt(std::max(0.0, eig.eigenvalues()(1))));
    if (fit.second_range_deg < kMinBallSpread_deg) {
      std::snprintf(buf, sizeof buf,
                    "%s: the ball joint turned about one axis only (%.1f° RMS about it, %.1f° about the next; at "
                    "least %.0f° needed to find its centre): move it in more than one plane",
                    who.c_str(), fit.range_deg, fit.second_range_deg, kMinBallSpread_deg);
      fail(source, 0, "--joint", buf);
    }
    m.limb_axis_s2 = joint.limb_axis();
    const BallSkinTurn b = fit_ball_skin_turn(poses, m, nominal_c1);
    fit.skin_turn = b.turn.norm();
    if (fit.skin_turn > 0.0) {
      const Eigen::Vector2d x = b.across.transpose() * b.turn, u = x / fit.skin_turn;
      fit.sigma_skin_turn = b.covariance.allFinite() ? std::sqrt(u.dot(b.covariance * u))
                                                     : std::numeric_limits<double>::infinity();
      if (fit.skin_turn >= kBallSkinTurnSignificance * fit.sigma_skin_turn) {
        m = with_ball_skin_turn(m, b.turn);
        m.sigma_skin_turn = fit.sigma_skin_turn;
      }
    }
    const CentreSolve c = solve_centres(on_the_bone(poses, m), nullptr, nominal_c1);
    m.centre_s1_mm = c.c1;
    m.centre_s2_mm = c.c2;
    m.rms_mm = c.rms_mm;
    m.sigma_centre_mm = worst_sigma(c.covariance.topLeftCorner<3, 3>());
    place_against_nominal(fit, nominal);
  }
  return fit;
}

void place_against_nominal(JointFit& fit, const JointGeometry& nominal) {
  const JointKinematics& m = fit.model;
  const Eigen::Vector3d d = nominal.centre() - m.centre_s1_mm;
  if (m.dof == 1) {
    fit.axis_off_deg = angle_between_deg(m.axis_s1, Eigen::Vector3d::UnitZ());
    fit.centre_off_mm = (d - d.dot(m.axis_s1) * m.axis_s1).norm();
  } else {
    fit.centre_off_mm = d.norm();
  }
}

std::string describe(const Joint& joint, const JointFit& fit) {
  const JointKinematics& m = fit.model;
  char buf[640];
  char refined[128] = "";
  if (fit.refined_chi2)
    std::snprintf(refined, sizeof refined, "; refined on the readings, their chi2/dof summed %.1f -> %.1f",
                  fit.refined_chi2->first, fit.refined_chi2->second);
  if (m.dof == 1) {
    char skin[160];
    if (fit.sigma_skin_turn == 0.0)
      std::snprintf(skin, sizeof skin, "skin turn not fitted (the hinge turned less than %.0f°)", kMinSkinTurnRange_deg);
    else if (m.skin_turn != 0.0)
      std::snprintf(skin, sizeof skin, "skin turn %.4f ±%.4f per turn", fit.skin_turn, fit.sigma_skin_turn);
    else
      std::snprintf(skin, sizeof skin, "skin turn %.4f ±%.4f per turn (within %.0fσ of 0: not kept)", fit.skin_turn,
                    fit.sigma_skin_turn, kSkinTurnSignificance);
    std::snprintf(buf, sizeof buf,
                  "%s: hinge axis [%.4f %.4f %.4f] ±%.3f° (%.2f° from z of S1), a point on it (%.2f, %.2f, %.2f) mm "
                  "±%.2f mm (%.2f mm from the nominal axis), %s; turned through %.1f° in %ld frames, poses %.3f mm "
                  "RMS about the model%s",
                  joint.id.c_str(), m.axis_s1.x(), m.axis_s1.y(), m.axis_s1.z(), m.sigma_axis_deg, fit.axis_off_deg,
                  m.centre_s1_mm.x(), m.centre_s1_mm.y(), m.centre_s1_mm.z(), m.sigma_centre_mm, fit.centre_off_mm,
                  skin, fit.range_deg, m.frames, m.rms_mm, refined);
  } else {
    char skin[200];
    if (m.skin_turn != 0.0)
      std::snprintf(skin, sizeof skin, "skin turn %.4f ±%.4f per turn of θ about [%.3f %.3f %.3f] in S2", m.skin_turn,
                    m.sigma_skin_turn, m.skin_axis_s2.x(), m.skin_axis_s2.y(), m.skin_axis_s2.z());
    else
      std::snprintf(skin, sizeof skin, "skin turn %.4f ±%.4f per turn of θ (within %.0fσ of none: not kept)",
                    fit.skin_turn, fit.sigma_skin_turn, kBallSkinTurnSignificance);
    std::snprintf(buf, sizeof buf,
                  "%s: ball centre (%.2f, %.2f, %.2f) mm in S1 ±%.2f mm (%.2f mm from the nominal), (%.2f, %.2f, %.2f) "
                  "mm in S2, %s; turned %.1f°/%.1f° RMS about its two main axes in %ld frames, poses %.3f mm RMS "
                  "about the model%s",
                  joint.id.c_str(), m.centre_s1_mm.x(), m.centre_s1_mm.y(), m.centre_s1_mm.z(), m.sigma_centre_mm,
                  fit.centre_off_mm, m.centre_s2_mm.x(), m.centre_s2_mm.y(), m.centre_s2_mm.z(), skin, fit.range_deg,
                  fit.second_range_deg, m.frames, m.rms_mm, refined);
  }
  return buf;
}

}  // namespace magdot::calibration
