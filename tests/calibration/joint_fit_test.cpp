// Joint calibration from poses: a hinge's axis, a point on it and its skin
// turn, a ball joint's centre and its skin turn, recovered from noisy poses of a known joint within their
// stated uncertainty; motions that do not excite the model are refused by
// name.
#include "calibration/joint_fit.h"

#include <gtest/gtest.h>

#include <random>

#include "common/error.h"
#include "support/test_support.h"

namespace magdot::calibration {
namespace {

constexpr double kRotSigma = 0.004;  // rad
constexpr double kPosSigma = 0.15;   // mm

Joint joint(int dof) {
  Joint j;
  j.id = dof == 1 ? "elbow" : "shoulder";
  j.dof = dof;
  return j;
}

// Poses of `truth` through `angles` (hinge: rad about the axis; ball: a
// rotation vector about the centre), each with rotation and translation
// noise of the stated covariance.
std::vector<PoseSample> poses_of(const JointKinematics& truth, const std::vector<Eigen::Vector3d>& angles, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01;
  Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();
  cov.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() * kRotSigma * kRotSigma;
  cov.bottomRightCorner<3, 3>() = Eigen::Matrix3d::Identity() * kPosSigma * kPosSigma;
  std::vector<PoseSample> out;
  for (size_t i = 0; i < angles.size(); ++i) {
    Pose p = truth.dof == 1 ? truth.hinge_pose(angles[i].x()) : truth.ball_pose(rot_vec(angles[i]) * truth.zero_R);
    p.R = p.R * rot_vec(kRotSigma * Eigen::Vector3d(n01(rng), n01(rng), n01(rng)));
    p.t += kPosSigma * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    out.push_back({0.01 * static_cast<double>(i), p, cov});
  }
  return out;
}

JointKinematics hinge_truth() {
  JointKinematics k;
  k.dof = 1;
  k.axis_s1 = Eigen::Vector3d(0.03, -0.02, 1.0).normalized();
  k.zero_R = rot_z(180.0);
  k.centre_s1_mm = Eigen::Vector3d(-27.0, 19.0, 0.0);
  k.centre_s2_mm = k.zero_R.transpose() * (k.centre_s1_mm - Eigen::Vector3d(1.0, 37.0, 0.5));
  return k;
}

JointKinematics ball_truth() {
  JointKinematics k;
  k.dof = 2;
  k.zero_R = rot_z(180.0);
  k.centre_s1_mm = Eigen::Vector3d(1.0, 18.0, -27.0);
  k.centre_s2_mm = k.zero_R.transpose() * (k.centre_s1_mm - Eigen::Vector3d(0.0, 36.0, 0.0));
  return k;
}

TEST(JointFit, FindsAHingesAxisAndAPointOnItWithinTheirSigma) {
  const JointKinematics truth = hinge_truth();
  std::vector<Eigen::Vector3d> angles;
  for (int i = 0; i < 1500; ++i) angles.emplace_back(deg2rad(60.0 - 60.0 * std::cos(0.01 * i)), 0, 0);
  JointGeometry nominal;  // SPEC §2: the axis z through (−25, 18, 0)
  const JointFit fit = fit_joint_kinematics(joint(1), nominal, poses_of(truth, angles, 3), "motion.csv");
  const JointKinematics& m = fit.model;
  std::printf("%s\n", describe(joint(1), fit).c_str());
  const double axis_err_deg = angle_between_deg(m.axis_s1, truth.axis_s1);
  EXPECT_LT(axis_err_deg, 4.0 * m.sigma_axis_deg);
  EXPECT_LT(m.sigma_axis_deg, 0.1);
  // The fitted line through the truth's: its point off the true axis.
  const Eigen::Vector3d d = m.centre_s1_mm - truth.centre_s1_mm;
  EXPECT_LT((d - d.dot(truth.axis_s1) * truth.axis_s1).norm(), 4.0 * m.sigma_centre_mm + 0.05);
  // The same point in S2, and the angle is SPEC §2's θ on average.
  for (double a : {0.2, 1.0, 2.0}) {
    const Pose fitted = m.hinge_pose(a), real = truth.hinge_pose(a);
    EXPECT_LT((fitted.t - real.t).norm(), 0.3) << a;
    EXPECT_NEAR(hinge_angle_deg(fitted.R), hinge_angle_deg(real.R), 0.2) << a;
  }
  EXPECT_NEAR(fit.range_deg, 120.0, 2.0);
  EXPECT_NEAR(fit.axis_off_deg, angle_between_deg(truth.axis_s1, Eigen::Vector3d::UnitZ()), 0.3);
  EXPECT_LT(m.rms_mm, 0.5);  // the poses' noise: 0.15 mm per axis, 0.004 rad at some 30 mm
  // A unit that turns with its bone keeps no skin turn.
  EXPECT_GT(fit.sigma_skin_turn, 0.0);
  EXPECT_EQ(m.skin_turn, 0.0) << fit.skin_turn << " ± " << fit.sigma_skin_turn;
}

// A unit that turns on the skin by 10 % of the flexion: the fit finds the
// turn within its σ, and the model's angle is the bone's arc again; over a
// short arc (60°) the turn is not fitted, for it trades off against the
// arc's radius there.
TEST(JointFit, FindsAHingesSkinTurnWhereTheMotionResolvesIt) {
  JointKinematics truth = hinge_truth();
  truth.skin_turn = 0.1;
  std::vector<Eigen::Vector3d> angles;
  for (int i = 0; i < 1500; ++i) angles.emplace_back(deg2rad(60.0 - 60.0 * std::cos(0.01 * i)), 0, 0);
  const JointFit fit = fit_joint_kinematics(joint(1), JointGeometry{}, poses_of(truth, angles, 11), "motion.csv");
  std::printf("%s\n", describe(joint(1), fit).c_str());
  const JointKinematics& m = fit.model;
  EXPECT_LT(m.sigma_skin_turn, 0.01);
  EXPECT_NEAR(m.skin_turn, truth.skin_turn, 4.0 * m.sigma_skin_turn);
  EXPECT_LT(m.rms_mm, 0.5);
  for (double a : {0.2, 1.0, 2.0}) {
    EXPECT_LT((m.hinge_pose(a).t - truth.hinge_pose(a).t).norm(), 0.3) << a;
    EXPECT_NEAR(hinge_angle_deg(m.hinge_arc(a)), hinge_angle_deg(truth.hinge_arc(a)), 0.2) << a;
  }
  std::vector<Eigen::Vector3d> short_arc;
  for (int i = 0; i < 1500; ++i) short_arc.emplace_back(deg2rad(50.0 - 30.0 * std::cos(0.01 * i)), 0, 0);
  const JointFit s = fit_joint_kinematics(joint(1), JointGeometry{}, poses_of(truth, short_arc, 12), "motion.csv");
  EXPECT_EQ(s.sigma_skin_turn, 0.0);
  EXPECT_EQ(s.model.skin_turn, 0.0);
  EXPECT_NE(describe(joint(1), s).find("skin turn not fitted"), std::string::npos);
}

TEST(JointFit, FindsABallJointsCentreWithinItsSigma) {
  const JointKinematics truth = ball_truth();
  std::vector<Eigen::Vector3d> angles;
  for (int i = 0; i < 1500; ++i)
    angles.emplace_back(0.6 * std::sin(0.011 * i), 0.5 * std::sin(0.017 * i + 1.0), 0.1 * std::sin(0.005 * i));
  const JointFit fit = fit_joint_kinematics(joint(2), JointGeometry{2}, poses_of(truth, angles, 5), "motion.csv");
  std::printf("%s\n", describe(joint(2), fit).c_str());
  EXPECT_LT((fit.model.centre_s1_mm - truth.centre_s1_mm).norm(), 4.0 * fit.model.sigma_centre_mm);
  EXPECT_LT((fit.model.centre_s2_mm - truth.centre_s2_mm).norm(), 4.0 * fit.model.sigma_centre_mm + 0.05);
  EXPECT_LT(fit.model.sigma_centre_mm, 0.2);
  EXPECT_NEAR(fit.centre_off_mm, (truth.centre_s1_mm - JointGeometry{2}.centre()).norm(), 0.5);
  // A unit that turns with its bone keeps no skin turn.
  EXPECT_GT(fit.sigma_skin_turn, 0.0);
  EXPECT_EQ(fit.model.skin_turn, 0.0) << fit.skin_turn << " ± " << fit.sigma_skin_turn;
}

// A unit that turns on the skin by 10 % of the limb's elevation about its x
// axis (across the limb): the fit finds the turn and its axis, and the
// model's rotation is the bone's again.
TEST(JointFit, FindsABallJointsSkinTurnAcrossItsLimb) {
  JointKinematics truth = ball_truth();
  truth.skin_turn = 0.1;
  truth.skin_axis_s2 = Eigen::Vector3d::UnitX();
  std::vector<Eigen::Vector3d> angles;
  for (int i = 0; i < 1500; ++i)
    angles.emplace_back(0.7 + 0.4 * std::sin(0.011 * i), 0.5 * std::sin(0.017 * i + 1.0), 0.1 * std::sin(0.005 * i));
  const JointFit fit = fit_joint_kinematics(joint(2), JointGeometry{2}, poses_of(truth, angles, 13), "motion.csv");
  std::printf("%s\n", describe(joint(2), fit).c_str());
  const JointKinematics& m = fit.model;
  EXPECT_LT(m.sigma_skin_turn, 0.01);
  EXPECT_NEAR(m.skin_turn, truth.skin_turn, 4.0 * m.sigma_skin_turn);
  EXPECT_LT(angle_between_deg(m.skin_axis_s2, truth.skin_axis_s2), 10.0);
  EXPECT_LT(m.rms_mm, 0.5);
  EXPECT_NE(describe(joint(2), fit).find("per turn of θ about"), std::string::npos);
  for (const Eigen::Vector3d& a : {Eigen::Vector3d(0.4, 0.2, 0.0), Eigen::Vector3d(1.0, -0.3, 0.1)}) {
    const Eigen::Matrix3d B = rot_vec(a) * truth.zero_R;
    const Pose unit = truth.ball_pose(B);
    EXPECT_LT(rad2deg(rot_log(m.ball_bone(unit.R) * B.transpose()).norm()), 0.3) << a.transpose();
    EXPECT_LT((m.ball_pose(m.ball_bone(unit.R)).t - unit.t).norm(), 0.3) << a.transpose();
  }
}

void expect_refused(const Joint& j, const JointGeometry& nominal, const std::vector<PoseSample>& poses,
                    const std::string& what) {
  try {
    fit_joint_kinematics(j, nominal, poses, "motion.csv");
    ADD_FAILURE() << "accepted: " << what;
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("motion.csv"), std::string::npos) << m;
    EXPECT_NE(m.find("'" + j.id + "'"), std::string::npos) << m;
    EXPECT_NE(m.find(what), std::string::npos) << m;
  }
}

TEST(JointFit, RefusesAHingeThatDidNotTurn) {
  std::vector<Eigen::Vector3d> angles;
  for (int i = 0; i < 1000; ++i) angles.emplace_back(deg2rad(40.0 + 6.0 * std::sin(0.01 * i)), 0, 0);
  expect_refused(joint(1), JointGeometry{}, poses_of(hinge_truth(), angles, 7), "° only, at least 20° needed");
}

TEST(JointFit, RefusesABallJointMovedInOnePlane) {
  std::vector<Eigen::Vector3d> angles;
  for (int i = 0; i < 1000; ++i) angles.emplace_back(0.8 * std::sin(0.01 * i), 0.0, 0.0);
  expect_refused(joint(2), JointGeometry{2}, poses_of(ball_truth(), angles, 9), "one axis only");
}

TEST(JointFit, RefusesTooFewFrames) {
  std::vector<Eigen::Vector3d> angles;
  for (int i = 0; i < 20; ++i) angles.emplace_back(0.05 * i, 0, 0);
  expect_refused(joint(1), JointGeometry{}, poses_of(hinge_truth(), angles, 1), "20 solved frames");
}

}  // namespace
}  // namespace magdot::calibration
