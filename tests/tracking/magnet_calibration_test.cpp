// Magnet calibration: the bundle's cost function against central
// differences (Ceres' GradientChecker), and both magnets recovered from the
// readings of a hinge's motion made with magnets off the rig's by their
// tolerances, in moment, direction and centre.
#include "tracking/magnet_calibration.h"

#include <gtest/gtest.h>

#include <random>
#include <tuple>

#include "common/kinematics.h"
#include "support/test_support.h"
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

TEST(MagnetCalibration, RecoversBothMagnetsFromAHingesMotion) {
  const Rig rig = load_rig(magdot::test::source_path("config/rigs/elbow.yaml"));
  const Unit &u1 = rig.units[0], &u2 = rig.units[1];
  // The real magnets: 3 %, 2° and 0.3 mm off the rig's.
  const Magnet m1 = with_magnet(u1.magnet, rot_x(2.0) * u1.magnet.moment() * 1.03,
                                u1.magnet.position_mm + Eigen::Vector3d(0.3, -0.3, 0.0));
  const Magnet m2 = with_magnet(u2.magnet, rot_y(-1.5) * u2.magnet.moment() * 0.97,
                                u2.magnet.position_mm + Eigen::Vector3d(-0.2, 0.3, 0.0));
  const JointGeometry g;
  std::mt19937 rng(5);
  std::vector<PairedFrame> frames;
  for (int i = 0; i < 200; ++i) {
    const double theta = 60.0 - 60.0 * std::cos(0.05 * i);
    const Pose pose = g.relative_pose({theta, 0.0});
    const Eigen::Vector3d e1(20, 5, -45), e2 = pose.R.transpose() * e1;
    PairedFrame f;
    f.proximal = readings(u1, m2, true, pose, e1, 0.5, rng);
    f.distal = readings(u2, m1, false, pose, e2, 0.5, rng);
    f.start = pose;
    frames.push_back(f);
  }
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
    EXPECT_LT(rad2deg(std::acos(std::min(1.0, got.moment_dir.dot(truth.moment_dir)))), 0.2);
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

}  // namespace
}  // namespace magdot::tracking
