// The robot model of the ROS 2 bridge and the URDF: its joints, composed
// from the root, give every segment the body model's pose.
#include <gtest/gtest.h>

#include <random>

#include "common/error.h"
#include "common/kinematics.h"
#include "common/rig.h"
#include "ros2/robot_model.h"
#include "ros2/urdf.h"
#include "support/test_support.h"

namespace magdot::ros2 {
namespace {

void expect_same_poses(const std::string& rig_file) {
  const Rig rig = load_rig(rig_file);
  const Body body = build_body(rig, default_geometry(rig));
  const RobotModel m = robot_model(rig, body, "test");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> theta(-170, 170), phi(-179, 179);
  for (int trial = 0; trial < 50; ++trial) {
    std::map<std::string, Angles> angles;
    for (const auto& j : rig.joints) angles[j.id] = {j.dof == 2 ? std::abs(theta(rng)) : theta(rng), j.dof == 2 ? phi(rng) : 0.0};
    std::map<std::string, Pose> want;
    body.unit_poses(rig, Pose{}, angles, {}, &want);
    const auto got = m.link_poses(angles);
    for (const auto& [segment, p] : want) {
      ASSERT_TRUE(got.count(segment)) << segment;
      EXPECT_LT((got.at(segment).t - p.t).norm(), 1e-9) << rig_file << " " << segment;
      EXPECT_LT((got.at(segment).R - p.R).norm(), 1e-12) << rig_file << " " << segment;
    }
  }
}

TEST(RobotModel, ItsJointsGiveTheBodyModelsPoses) {
  for (const char* rig : {"body", "elbow", "shoulder", "hip_placed"})
    expect_same_poses(test::source_path(std::string("config/rigs/") + rig + ".yaml"));
}

TEST(RobotModel, EachHingeIsOneRevoluteJointAndEachBallTwoThetaBeforePhi) {
  const Rig rig = load_rig(test::source_path("config/rigs/body.yaml"));
  const RobotModel m = robot_model(rig, build_body(rig, default_geometry(rig)), "body");
  std::vector<std::string> names;
  for (const RobotJoint* j : m.moving()) names.push_back(j->name);
  ASSERT_EQ(names.size(), 4u + 2u * 6u);
  EXPECT_EQ(names[0], "hip_l_theta");
  EXPECT_EQ(names[1], "hip_l_phi");
  EXPECT_EQ(names[2], "knee_l_theta");
  EXPECT_EQ(m.links.front(), "pelvis");
  // φ turns about z of the proximal unit, θ about the turned y: SPEC §2's Rz(φ) Ry(θ).
  for (const auto& j : m.joints) {
    if (!j.revolute) continue;
    const bool hinge = rig.find_joint(j.body_joint)->dof == 1;
    EXPECT_EQ(j.axis, j.phi || hinge ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY()) << j.name;
  }
}

// A unit turned on its segment (its limb axis off z, as `magdot place`
// turned the body's hips' distal units) moves as an unturned one turned by a
// fixed rotation (kinematics.h), so its joint is still θ and φ as two
// revolute joints: the shipped body, and the body with its hips straight.
TEST(RobotModel, ATurnedUnitsJointIsStillTwoRevoluteJoints) {
  const Rig rig = load_rig(test::source_path("config/rigs/body.yaml"));
  ASSERT_FALSE(rig.find_joint("hip_l")->limb_axis_in_distal->isApprox(Eigen::Vector3d::UnitZ()));
  expect_same_poses(test::source_path("config/rigs/body.yaml"));
  const std::string dir = test::scratch_dir("robot_model_axis");
  std::string text = test::read_file(test::source_path("config/rigs/body.yaml"));
  for (const char* hip : {"  - id: hip_l\n", "  - id: hip_r\n"}) {
    const auto at = text.find("limb_axis_in_distal: [-1, 0, 0]", text.find(hip));
    ASSERT_NE(at, std::string::npos) << hip;
    text.replace(at, std::string("limb_axis_in_distal: [-1, 0, 0]").size(), "limb_axis_in_distal: [0, 0, 1]");
  }
  test::write_file(dir + "/rig.yaml", text);
  expect_same_poses(dir + "/rig.yaml");
}

TEST(Geometry, RollPitchYawInvertsTheRigsRotation) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> a(-179, 179), p(-89, 89);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Matrix3d R = rot_z(a(rng)) * rot_y(p(rng)) * rot_x(a(rng));
    const Eigen::Vector3d rpy = rpy_deg(R);
    EXPECT_LT((rot_z(rpy.z()) * rot_y(rpy.y()) * rot_x(rpy.x()) - R).norm(), 1e-12);
  }
  for (double pitch : {90.0, -90.0}) {
    const Eigen::Matrix3d R = rot_z(30) * rot_y(pitch) * rot_x(-50);
    const Eigen::Vector3d rpy = rpy_deg(R);
    EXPECT_LT((rot_z(rpy.z()) * rot_y(rpy.y()) * rot_x(rpy.x()) - R).norm(), 1e-9) << pitch;
  }
}

TEST(Urdf, HasEveryLinkAndJointOnce) {
  const Rig rig = load_rig(test::source_path("config/rigs/body.yaml"));
  const RobotModel m = robot_model(rig, build_body(rig, default_geometry(rig)), "body");
  const std::string u = urdf(m);
  auto count = [&](const std::string& s) {
    size_t n = 0;
    for (size_t at = u.find(s); at != std::string::npos; at = u.find(s, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("<link name="), m.links.size());
  EXPECT_EQ(count("<joint name="), m.joints.size());
  EXPECT_EQ(count("type=\"revolute\""), 16u);
  EXPECT_EQ(count("<robot name=\"body\">"), 1u);
}

}  // namespace
}  // namespace magdot::ros2
