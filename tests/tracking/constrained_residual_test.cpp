// The constrained tracker's cost function: its analytic Jacobians (the pose
// through the hinge's axis or the ball's centre, and the shared field turned
// into S2) against central differences (Ceres' GradientChecker), on either
// unit, for a hinge and a ball joint (each with and without a skin turn),
// with a unit's own background and with the shared field.
#include "tracking/constrained_residual.h"

#include <gtest/gtest.h>

#include "support/test_support.h"
#include "tracking/residual_check.h"

namespace magdot::tracking {
namespace {

struct Case {
  int dof;
  bool on_proximal;
  bool shared;
  double skin_turn = 0.0;
};

JointKinematics kinematics(int dof, double skin_turn = 0.0) {
  JointKinematics k;
  k.skin_turn = skin_turn;
  k.skin_axis_s2 = Eigen::Vector3d(1.0, 0.2, -0.1).normalized();
  k.dof = dof;
  k.axis_s1 = Eigen::Vector3d(0.05, -0.03, 1.0).normalized();
  k.zero_R = rot_z(181.0) * rot_x(2.0);
  k.centre_s1_mm = Eigen::Vector3d(-25.0, 18.0, dof == 1 ? 0.5 : -25.0);
  k.centre_s2_mm = Eigen::Vector3d(-24.0, 17.5, dof == 1 ? 1.0 : -24.0);
  return k;
}

class ConstrainedResidualJacobians : public ::testing::TestWithParam<Case> {};

TEST_P(ConstrainedResidualJacobians, AgreeWithCentralDifferences) {
  const Case c = GetParam();
  const Rig rig = load_rig(magdot::test::source_path("config/rigs/elbow.yaml"));
  const Unit& side = rig.units[c.on_proximal ? 0 : 1];
  const Magnet& partner = rig.units[c.on_proximal ? 1 : 0].magnet;
  const auto readings = test::readings_of(side);
  const JointKinematics k = kinematics(c.dof, c.skin_turn);
  BackgroundModel bg;
  bg.shared = c.shared;
  bg.reference_uT = Eigen::Vector3d(12.0, -30.0, 21.0);
  const Eigen::Matrix3d R0 = rot_z(150.0) * rot_x(10.0) * rot_y(7.0);
  const ConstrainedUnitResidual f(readings, partner, partner.octupole_mm2(), c.on_proximal, k, R0, bg);
  const double q[3] = {c.dof == 1 ? 0.9 : 0.12, -0.2, 0.07}, field[3] = {-14.0, 8.0, 33.0};
  EXPECT_TRUE(test::jacobians_agree(f, {q, field}));
  EXPECT_FALSE(test::jacobians_agree(test::SpoiledJacobians(f), {q, field})) << "the check cannot fail";
}

INSTANTIATE_TEST_SUITE_P(Models, ConstrainedResidualJacobians,
                         ::testing::Values(Case{1, true, false}, Case{1, false, false}, Case{1, true, true},
                                           Case{1, false, true}, Case{2, true, false}, Case{2, false, false},
                                           Case{2, true, true}, Case{2, false, true}, Case{1, true, false, 0.12},
                                           Case{1, false, true, -0.08}, Case{2, true, false, 0.1},
                                           Case{2, false, true, -0.12}),
                         [](const auto& info) {
                           return std::string(info.param.dof == 1 ? "Hinge" : "Ball") +
                                  (info.param.skin_turn != 0.0 ? "SkinTurn" : "") +
                                  (info.param.on_proximal ? "Proximal" : "Distal") +
                                  (info.param.shared ? "SharedField" : "OwnBackground");
                         });

// The model's pose keeps the centre where it is in both frames, and a
// hinge's axis too.
TEST(ConstrainedPose, KeepsTheCentreAndTheAxisFixedInBothFrames) {
  for (int dof : {1, 2}) {
    const JointKinematics k = kinematics(dof);
    const Eigen::Matrix3d R0 = rot_z(150.0) * rot_x(10.0);
    for (double a : {-1.0, 0.3, 2.0}) {
      const double q[3] = {a, 0.5 * a, -0.2 * a};
      const Pose p = constrained_pose(k, R0, q);
      EXPECT_LT((p.apply(k.centre_s2_mm) - k.centre_s1_mm).norm(), 1e-9);
      if (dof == 1) {
        const Pose p0 = k.hinge_pose(0.0);
        EXPECT_LT((p.R * (p0.R.transpose() * k.axis_s1) - k.axis_s1).norm(), 1e-12);
        EXPECT_NEAR(rot_log(p.R * k.zero_R.transpose()).dot(k.axis_s1), a, 1e-12);
      }
    }
  }
}

// With a skin turn s the unit turns by (1 + s) θ while its point on the
// axis stays where the bone's arc, by θ, puts it; the joint's angle is
// the arc's.
TEST(ConstrainedPose, AHingesSkinTurnTurnsTheUnitBeyondItsArc) {
  const double s = 0.1;
  const JointKinematics k = kinematics(1, s);
  const Eigen::Matrix3d R0 = Eigen::Matrix3d::Identity();
  for (double a : {-0.8, 0.4, 1.9}) {
    const double q[3] = {a, 0.0, 0.0};
    const Pose p = constrained_pose(k, R0, q);
    EXPECT_NEAR(rot_log(p.R * k.zero_R.transpose()).dot(k.axis_s1), (1.0 + s) * a, 1e-12);
    EXPECT_LT((p.t + k.hinge_arc(a) * k.centre_s2_mm - k.centre_s1_mm).norm(), 1e-9);
    EXPECT_NEAR(rot_log(joint_rotation(k, R0, q) * k.zero_R.transpose()).dot(k.axis_s1), a, 1e-12);
    // A point off the axis on the unit does not stay on the arc.
    const Eigen::Vector3d off = k.centre_s2_mm + Eigen::Vector3d(5.0, 0.0, 0.0);
    EXPECT_GT((p.apply(off) - (p.t + k.hinge_arc(a) * off)).norm(), 0.1);
  }
}

// A ball joint's skin turn turns the unit about its own origin by s θ,
// θ the bone's elevation, while the bone turns about the centre: the
// joint's rotation is the bone's, and the unit's pose gives it back.
TEST(ConstrainedPose, ABallJointsSkinTurnTurnsTheUnitOnItsBone) {
  const double s = 0.1;
  const JointKinematics k = kinematics(2, s);
  const Eigen::Matrix3d R0 = rot_z(30.0) * rot_y(40.0) * rot_z(180.0);
  for (double a : {-0.3, 0.1, 0.3}) {
    const double q[3] = {0.3 * a, a, -0.2 * a};
    const Pose p = constrained_pose(k, R0, q);
    const Eigen::Matrix3d B = joint_rotation(k, R0, q);
    const double theta = std::acos((B * k.limb_axis_s2).z());
    ASSERT_GT(theta, 0.3);
    EXPECT_LT((rot_log(B.transpose() * p.R) - s * theta * k.skin_axis_s2).norm(), 1e-12);
    EXPECT_LT((p.t + B * k.centre_s2_mm - k.centre_s1_mm).norm(), 1e-9);
    EXPECT_LT(rot_log(k.ball_bone(p.R) * B.transpose()).norm(), 1e-12);
    // The centre does not stay put in the unit's frame.
    EXPECT_GT((p.apply(k.centre_s2_mm) - k.centre_s1_mm).norm(), 0.5);
  }
}

}  // namespace
}  // namespace magdot::tracking
