// The body model poses the shipped ten-joint body from joint angles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "body_model/skeleton.h"
#include "common/error.h"
#include "common/geometry.h"
#include "support/test_support.h"

namespace magdot::body_model {
namespace {

const Rig& body_rig() {
  static const Rig rig = load_rig(test::source_path("config/rigs/body.yaml"));
  return rig;
}

std::map<std::string, Pose> by_id(const Skeleton& s) {
  std::map<std::string, Pose> m;
  for (const auto& p : s.segments()) m[p.segment] = p.world;
  return m;
}

TEST(Skeleton, ZeroAnglesGiveTheRestPose) {
  const Skeleton s(body_rig());
  const auto p = by_id(s);
  ASSERT_EQ(p.size(), 12u);  // pelvis, torso, and two each of thigh, shank, upper arm, forearm, hand
  EXPECT_TRUE(p.at("pelvis").t.isZero());
  // forearm_l rests 300 mm below upper_arm_l, unturned.
  EXPECT_NEAR((p.at("forearm_l").t - p.at("upper_arm_l").t - Eigen::Vector3d(0, 0, -300)).norm(), 0, 1e-9);
  EXPECT_NEAR(rotation_between_deg(p.at("upper_arm_l").R, p.at("forearm_l").R), 0, 1e-9);
}

TEST(Skeleton, TheElbowTurnsTheForearmByItsAngleAndKeepsTheBones) {
  Skeleton s(body_rig());
  const auto rest = by_id(s);
  for (double theta : {30.0, 90.0, 135.0}) {
    JointReading r;
    r.t_s = theta;
    r.angles.theta_deg = theta;
    s.update("elbow_l", r);
    const auto p = by_id(s);
    EXPECT_NEAR(rotation_between_deg(p.at("upper_arm_l").R, p.at("forearm_l").R), theta, 1e-6) << theta;
    // Rigid bones: the hand stays 260 mm from the forearm's origin, and the
    // upper arm does not move.
    EXPECT_NEAR((p.at("hand_l").t - p.at("forearm_l").t).norm(), 260.0, 1e-6);
    EXPECT_NEAR((p.at("upper_arm_l").t - rest.at("upper_arm_l").t).norm(), 0, 1e-9);
    // The other arm stays at rest.
    EXPECT_NEAR((p.at("hand_r").t - rest.at("hand_r").t).norm(), 0, 1e-9);
  }
  EXPECT_DOUBLE_EQ(*s.latest_t(), 135.0);
  // A reading that came late does not turn the forearm back.
  JointReading late;
  late.t_s = 50;
  EXPECT_FALSE(s.update("elbow_l", late));
  EXPECT_DOUBLE_EQ(s.reading("elbow_l")->angles.theta_deg, 135.0);
}

TEST(Skeleton, AtAGivenTimeEachJointShowsItsNearestReading) {
  Skeleton s(body_rig());
  for (double t : {1.0, 2.0, 3.0}) {
    JointReading r;
    r.t_s = t;
    r.angles.theta_deg = 10 * t;
    s.update("elbow_l", r);
  }
  EXPECT_DOUBLE_EQ(s.reading_at("elbow_l", 2.2)->angles.theta_deg, 20.0);
  EXPECT_DOUBLE_EQ(s.reading_at("elbow_l", 2.5)->angles.theta_deg, 20.0);  // the earlier of two as near
  EXPECT_DOUBLE_EQ(s.reading_at("elbow_l", 9.0)->angles.theta_deg, 30.0);
  EXPECT_EQ(s.reading_at("elbow_r", 2.0), nullptr);
  const auto p = s.segments_at(1.0);
  const auto& arm = *std::find_if(p.begin(), p.end(), [](const SegmentPose& x) { return x.segment == "forearm_l"; });
  const auto& upper = *std::find_if(p.begin(), p.end(), [](const SegmentPose& x) { return x.segment == "upper_arm_l"; });
  EXPECT_NEAR(rotation_between_deg(upper.world.R, arm.world.R), 10.0, 1e-6);
}

TEST(Skeleton, ABallJointTurnsTheLimbByTheta) {
  Skeleton s(body_rig());
  JointReading r;
  r.angles = {40.0, 0.0};
  s.update("shoulder_l", r);
  const auto p = by_id(s);
  EXPECT_NEAR(rotation_between_deg(p.at("torso").R, p.at("upper_arm_l").R), 40.0, 1e-6);
}

TEST(Skeleton, RefusesUnknownJointsAndNonFiniteAngles) {
  Skeleton s(body_rig());
  JointReading r;
  EXPECT_NE(test::error_of([&] { s.update("tail", r); }).find("unknown joint 'tail'"), std::string::npos);
  r.angles.theta_deg = NAN;
  EXPECT_NE(test::error_of([&] { s.update("elbow_l", r); }).find("not finite"), std::string::npos);
  EXPECT_FALSE(s.latest_t().has_value());
}

}  // namespace
}  // namespace magdot::body_model
