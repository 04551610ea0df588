// Magnet calibration: the bundles' cost functions against central
// differences (Ceres' GradientChecker), and both magnets recovered from the
// readings of a hinge's motion made with magnets off the rig's by their
// tolerances, in moment, direction and centre: by the free bundle, and by
// the joint bundle with the hinge's kinematics, which it also takes back
// from a start off them.
#include "tracking/magnet_calibration.h"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <random>
#include <tuple>

#include "common/error.h"
#include "common/kinematics.h"
#include "support/test_support.h"
#include "tracking/joint_bundle_residual.h"
#include "tracking/joint_model.h"
#include "tracking/magnet_bundle_residual.h"
#include "tracking/residual_check.h"

namespace magdot::tracking {
namespace {

TEST(MagnetBundleResidual, JacobiansAgreeWithCentralDifferences) {
  const Rig rig = load_rig(magdot::test::source_path("config/rigs/elbow.yaml"));
  for (bool prox : {true, false}) {
    const Unit& side = rig.units[prox ? 0 : 1];
    const Magnet& partner = rig.units[prox ? 1 : 0].magnet;
    const auto readings = test::readings_of(side);
    const MagnetBundleResidual f(readings, partner, true, prox, rot_z(150.0) * rot_x(10.0));
    const Eigen::Vector3d m = partner.moment() * 1.02 + Eigen::Vector3d(0.003, -0.002, 0.001);
    const Eigen::Vector3d c = partner.position_mm + Eigen::Vector3d(0.3, -0.2, 0.25);
    const double w[3] = {0.12, -0.2, 0.07}, t[3] = {5.0, 46.0, -3.0}, g[3] = {-14.0, 8.0, 33.0};
    EXPECT_TRUE(test::jacobians_agree(f, {w, t, g, m.data(), c.data()}, 1e-5)) << prox;
    EXPECT_FALSE(test::jacobians_agree(test::SpoiledJacobians(f), {w, t, g, m.data(), c.data()}, 1e-5))
        << "the check cannot fail";
  }
}

TEST(JointBundleResidual, JacobiansAgreeWithCentralDifferences) {
  const Rig rig = load_rig(magdot::test::source_path("config/rigs/elbow.yaml"));
  for (const int dof : {1, 2})
    for (const bool prox : {true, false}) {
      const Unit& side = rig.units[prox ? 0 : 1];
      const Magnet& partner = rig.units[prox ? 1 : 0].magnet;
      const auto readings = test::readings_of(side);
      JointKinematics k;
      k.dof = dof;
      k.axis_s1 = Eigen::Vector3d(0.05, -0.03, 1.0).normalized();
      k.zero_R = rot_z(181.0) * rot_x(2.0);
      k.centre_s1_mm = Eigen::Vector3d(-25.0, 18.0, dof == 1 ? 0.5 : -25.0);
      k.centre_s2_mm = Eigen::Vector3d(-24.0, 17.5, dof == 1 ? 1.0 : -24.0);
      k.skin_turn = dof == 1 ? 0.05 : 0.1;
      k.skin_axis_s2 = Eigen::Vector3d(1.0, 0.2, -0.1).normalized();
      BackgroundModel bg;
      bg.shared = prox;
      bg.reference_uT = Eigen::Vector3d(12.0, -30.0, 21.0);
      const JointBundleResidual f(readings, partner, true, prox, k, rot_z(150.0) * rot_x(10.0), bg);
      const Eigen::Vector3d m = partner.moment() * 1.02 + Eigen::Vector3d(0.003, -0.002, 0.001);
      const Eigen::Vector3d c = partner.position_mm + Eigen::Vector3d(0.3, -0.2, 0.25);
      const double q[3] = {dof == 1 ? 0.9 : 0.12, -0.2, 0.07}, field[3] = {-14.0, 8.0, 33.0};
      const double moves[8] = {0.004, -0.003, 0.002, 0.001, 0.3, -0.2, 0.1, 0.25};
      const std::vector<const double*> x{q, field, m.data(), c.data(), moves};
      EXPECT_TRUE(test::jacobians_agree(f, x, 1e-5)) << dof << prox;
      EXPECT_FALSE(test::jacobians_agree(test::SpoiledJacobians(f), x, 1e-5)) << "the check cannot fail";
    }
}

// The readings of one unit seeing `partner` at `pose`, with a background
// and the noise σ.
std::vector<WeightedReading> readings(const Unit& u, const Magnet& partner, bool prox, const Pose& pose,
                                      const Eigen::Vector3d& background, double sigma, std::mt19937& rng) {
  std::normal_distribution<double> n01;
  std::vector<WeightedReading> out;
  for (const auto& s : u.sensors_mm) {
    const Eigen::Vector3d b = joint_model_field(partner, 0.0, prox, pose, s, nullptr, nullptr) + background;
    out.push_back({s, b + sigma * Eigen::Vector3d(n01(rng), n01(rng), n01(rng)), Eigen::Vector3d::Constant(1.0 / sigma)});
  }
  return out;
}

// A hinge's motion (SPEC §2's elbow, 0-120°) seen with magnets off the
// rig's: 3 %, 2° and 0.3 mm.
struct HingeMotion {
  Magnet m1, m2;
  std::vector<PairedFrame> frames;
};
HingeMotion hinge_motion(const Unit& u1, const Unit& u2) {
  HingeMotion h;
  h.m1 = with_magnet(u1.magnet, rot_x(2.0) * u1.magnet.moment() * 1.03,
                     u1.magnet.position_mm + Eigen::Vector3d(0.3, -0.3, 0.0));
  h.m2 = with_magnet(u2.magnet, rot_y(-1.5) * u2.magnet.moment() * 0.97,
                     u2.magnet.position_mm + Eigen::Vector3d(-0.2, 0.3, 0.0));
  const JointGeometry g;
  std::mt19937 rng(5);
  for (int i = 0; i < 200; ++i) {
    const double theta = 60.0 - 60.0 * std::cos(0.05 * i);
    const Pose pose = g.relative_pose({theta, 0.0});
    const Eigen::Vector3d e1(20, 5, -45), e2 = pose.R.transpose() * e1;
    PairedFrame f;
    f.proximal = readings(u1, h.m2, true, pose, e1, 0.5, rng);
    f.distal = readings(u2, h.m1, false, pose, e2, 0.5, rng);
    f.start = pose;
    h.frames.push_back(f);
  }
  return h;
}

TEST(MagnetCalibration, RecoversBothMagnetsFromAHingesMotion) {
  const Rig rig = load_rig(magdot::test::source_path("config/rigs/elbow.yaml"));
  const Unit &u1 = rig.units[0], &u2 = rig.units[1];
  const HingeMotion h = hinge_motion(u1, u2);
  const Magnet &m1 = h.m1, &m2 = h.m2;
  const std::vector<PairedFrame>& frames = h.frames;
  const MagnetFit fit = fit_magnets(u1, u2, frames, FieldModel::kDipole);
  std::printf("moments %.5f / %.5f (true %.5f / %.5f), centres off by %.3f / %.3f mm, chi2/dof %.3f\n",
              fit.proximal.moment_Am2, fit.distal.moment_Am2, m1.moment_Am2, m2.moment_Am2,
              (fit.proximal.position_mm - m1.position_mm).norm(), (fit.distal.position_mm - m2.position_mm).norm(),
              fit.chi2_per_dof_fitted);
  for (const auto& [got, truth, rig_magnet] :
       {std::tuple{fit.proximal, m1, u1.magnet}, std::tuple{fit.distal, m2, u2.magnet}}) {
    // The size is the weaker: scaling both moments with the units' distance
    // changes the fields only through their shape across the array.
    EXPECT_NEAR(got.moment_Am2 / truth.moment_Am2, 1.0, 0.015);
    EXPECT_LT(angle_between_deg(got.moment_dir, truth.moment_dir), 0.2);
    // A centre is seen only through the field's shape across the array, so
    // the fit moves it part of the way from the rig's towards the truth
    // across the hinge's axis (z of both units here); along it the motion
    // sees no shift of both centres at all.
    EXPECT_LT((got.position_mm - truth.position_mm).head<2>().norm(),
              0.75 * (rig_magnet.position_mm - truth.position_mm).head<2>().norm());
  }
  EXPECT_NEAR(fit.chi2_per_dof_fitted, 1.0, 0.1);
  EXPECT_EQ(fit.frames, 200);
}

// The same motion read by sensors each turned on its board (0.2° each way,
// the prior's σ): the free bundle with the sensors' turns finds the magnets
// as without them and the turns against their unit's mean, where without
// them the turns leave χ² high. A unit's mean turn is one of the unit
// itself, which every frame's pose takes up: the prior holds it.
TEST(MagnetCalibration, FindsTheSensorsTurnsWithTheMagnets) {
  const Rig rig = load_rig(magdot::test::source_path("config/rigs/elbow.yaml"));
  const Unit &u1 = rig.units[0], &u2 = rig.units[1];
  HingeMotion h = hinge_motion(u1, u2);
  std::mt19937 rng(11);
  std::normal_distribution<double> turn(0.0, deg2rad(kSensorTurnSigma_deg));
  std::vector<Eigen::Vector3d> truth[2];
  for (auto& t : truth)
    for (size_t s = 0; s < u1.sensors_mm.size(); ++s) t.emplace_back(turn(rng), turn(rng), turn(rng));
  for (PairedFrame& f : h.frames)
    for (int side = 0; side < 2; ++side) {
      std::vector<WeightedReading>& readings = side == 0 ? f.proximal : f.distal;
      for (size_t s = 0; s < readings.size(); ++s) readings[s].b_uT = rot_vec(truth[side][s]) * readings[s].b_uT;
    }
  const MagnetFit without = fit_magnets(u1, u2, h.frames, FieldModel::kDipole);
  const MagnetFit with = fit_magnets(u1, u2, h.frames, FieldModel::kDipole, true);
  EXPECT_TRUE(without.proximal_turns.empty());
  ASSERT_EQ(with.proximal_turns.size(), u1.sensors_mm.size());
  ASSERT_EQ(with.distal_turns.size(), u2.sensors_mm.size());
  // Each turn less its unit's mean: RMS of the fit's error and of the turns.
  double off = 0.0, size = 0.0;
  for (int side = 0; side < 2; ++side) {
    const std::vector<Eigen::Vector3d>& got = side == 0 ? with.proximal_turns : with.distal_turns;
    const double n = static_cast<double>(got.size());
    Eigen::Vector3d mean_got = Eigen::Vector3d::Zero(), mean_truth = Eigen::Vector3d::Zero();
    for (size_t s = 0; s < got.size(); ++s) mean_got += got[s] / n, mean_truth += truth[side][s] / n;
    for (size_t s = 0; s < got.size(); ++s) {
      off += (got[s] - mean_got - truth[side][s] + mean_truth).squaredNorm();
      size += (truth[side][s] - mean_truth).squaredNorm();
    }
  }
  std::printf("sensors' turns %.3f° RMS about their units' mean, the fit's off them by %.3f°; chi2/dof %.3f "
              "without them, %.3f with\n",
              rad2deg(std::sqrt(size / 60.0)), rad2deg(std::sqrt(off / 60.0)), without.chi2_per_dof_fitted,
              with.chi2_per_dof_fitted);
  EXPECT_LT(std::sqrt(off / size), 0.7);
  EXPECT_NEAR(with.chi2_per_dof_fitted, 1.0, 0.1);
  EXPECT_GT(without.chi2_per_dof_fitted, with.chi2_per_dof_fitted + 0.2);
  for (const auto& [got, truth_m] : {std::pair{with.proximal, h.m1}, std::pair{with.distal, h.m2}}) {
    EXPECT_NEAR(got.moment_Am2 / truth_m.moment_Am2, 1.0, 0.015);
    EXPECT_LT(angle_between_deg(got.moment_dir, truth_m.moment_dir), 0.3);
  }
}

// A frame whose reading cannot be evaluated leaves both solves unusable:
// they are refused, naming the option, not returned as if fitted.
TEST(MagnetCalibration, AFitThatCannotBeEvaluatedIsRefused) {
  const Rig rig = load_rig(magdot::test::source_path("config/rigs/elbow.yaml"));
  const Unit &u1 = rig.units[0], &u2 = rig.units[1];
  HingeMotion h = hinge_motion(u1, u2);
  h.frames[17].proximal[3].b_uT.x() = std::numeric_limits<double>::quiet_NaN();
  JointKinematics k;
  k.dof = 1;
  k.zero_R = rot_z(180.0);
  k.centre_s1_mm = Eigen::Vector3d(-25.0, 18.0, 0.0);
  k.centre_s2_mm = Eigen::Vector3d(25.0, 18.0, 0.0);
  const std::vector<std::function<void()>> fits = {
      [&] { fit_magnets(u1, u2, h.frames, FieldModel::kDipole); },
      [&] { fit_joint_bundle(u1, u2, u1.magnet, u2.magnet, k, h.frames, std::nullopt, FieldModel::kDipole); }};
  for (const auto& fit : fits) {
    try {
      fit();
      ADD_FAILURE() << "a fit with a NaN reading was returned";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("--fit-magnets: the magnets' fit failed"), std::string::npos) << e.what();
    }
  }
}

TEST(MagnetCalibration, TheJointBundleTakesAHingesMagnetsAndKinematicsTogether) {
  const Rig rig = load_rig(magdot::test::source_path("config/rigs/elbow.yaml"));
  const Unit &u1 = rig.units[0], &u2 = rig.units[1];
  HingeMotion h = hinge_motion(u1, u2);
  // SPEC §2's hinge: z through (−h, D/2, 0) in S1; at θ = 0 S2 faces S1 from (0, D, 0).
  JointKinematics truth;
  truth.dof = 1;
  truth.zero_R = rot_z(180.0);
  truth.centre_s1_mm = Eigen::Vector3d(-25.0, 18.0, 0.0);
  truth.centre_s2_mm = Eigen::Vector3d(25.0, 18.0, 0.0);
  // The start: the axis 0.5° off in S1 and 0.4° in S2, its points 0.4 mm
  // off across it; the frames' poses those of the start at their angles.
  JointKinematics::Moves off;
  off << 0.009, 0.0, 0.0, -0.007, 0.4, 0.0, 0.0, -0.4;
  const JointKinematics start = truth.moved(off);
  for (size_t i = 0; i < h.frames.size(); ++i) {
    double q[3];
    Eigen::Matrix3d R0;
    constrained_start(truth, h.frames[i].start, q, R0);
    h.frames[i].start = start.hinge_pose(q[0]);
  }
  const JointBundle b =
      fit_joint_bundle(u1, u2, u1.magnet, u2.magnet, start, h.frames, std::nullopt, FieldModel::kDipole);
  for (const auto& [got, real] : {std::pair{b.magnets.proximal, h.m1}, std::pair{b.magnets.distal, h.m2}}) {
    EXPECT_NEAR(got.moment_Am2 / real.moment_Am2, 1.0, 0.015);
    EXPECT_LT(angle_between_deg(got.moment_dir, real.moment_dir), 0.2);
  }
  const double axis_s1 = angle_between_deg(b.model.axis_s1, truth.axis_s1);
  const Eigen::Vector3d axis_s2 = b.model.zero_R.transpose() * b.model.axis_s1;
  const double axis_s2_off = angle_between_deg(axis_s2, Eigen::Vector3d::UnitZ());
  std::printf("axis %.3f° / %.3f° off (start 0.52° / 0.40°), chi2/dof %.3f\n", axis_s1, axis_s2_off,
              b.magnets.chi2_per_dof_fitted);
  EXPECT_LT(axis_s1, 0.1);
  EXPECT_LT(axis_s2_off, 0.1);
  // The points on the axis, across it: a shift along it is no hinge's to see.
  EXPECT_LT((b.model.centre_s1_mm - truth.centre_s1_mm).head<2>().norm(), 0.15);
  EXPECT_LT((b.model.centre_s2_mm - truth.centre_s2_mm).head<2>().norm(), 0.15);
  EXPECT_NEAR(b.magnets.chi2_per_dof_fitted, 1.0, 0.1);
  EXPECT_EQ(b.magnets.frames, 200);
}

}  // namespace
}  // namespace magdot::tracking
