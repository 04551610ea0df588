// The Cramér-Rao bound of the joint models (tracking/crlb.h): the free
// per-frame model as before, the joint's kinematics and the shared field
// lowering it, and the joint model's bound against one computed here
// independently, from the readings differentiated in the angle itself.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "common/kinematics.h"
#include "common/physics/multipole_field.h"
#include "common/rig.h"
#include "support/test_support.h"
#include "tracking/crlb.h"
#include "tracking/joint_model.h"

namespace magdot::tracking {
namespace {

const Eigen::Vector3d kEarthInS1(20.0, 5.0, -45.0);

// Both units' partner-magnet readings for the joint at `a` (a ball's unit
// turned about its limb by `twist_deg` more than the geometry's), plus a
// background per unit or the one field in S1 turned into S2 (the models'
// predictions).
Eigen::VectorXd readings(const Rig& rig, JointGeometry g, const Angles& a, double twist_deg, const Eigen::Vector3d& b1,
                         const Eigen::Vector3d& b2, bool shared) {
  const Joint& j = rig.joints[0];
  const Unit& u1 = *rig.find_unit(j.proximal);
  const Unit& u2 = *rig.find_unit(j.distal);
  g.twist_deg += twist_deg;
  const Pose p = g.relative_pose(a);
  Eigen::VectorXd b(3 * (u1.sensors_mm.size() + u2.sensors_mm.size()));
  size_t row = 0;
  for (const Unit* u : {&u1, &u2}) {
    const bool prox = u == &u1;
    const Magnet& partner = prox ? u2.magnet : u1.magnet;
    const Eigen::Vector3d bg = prox ? b1 : shared ? Eigen::Vector3d(p.R.transpose() * b1) : b2;
    for (const auto& s : u->sensors_mm) {
      b.segment<3>(row) = joint_model_field(partner, partner.octupole_mm2(), prox, p, s, nullptr, nullptr) + bg;
      row += 3;
    }
  }
  return b;
}

// σθ and σφ of the joint from the Fisher information of those readings in
// its rotations (a hinge's angle; a ball's θ, φ and its twist, which its
// model of a centre alone leaves free) and the backgrounds, all by central
// differences; the noise as SPEC §1.
std::pair<double, double> bound_by_differences(const Rig& rig, const JointGeometry& g, const Angles& a, bool shared) {
  const Joint& j = rig.joints[0];
  const Unit& u1 = *rig.find_unit(j.proximal);
  const Unit& u2 = *rig.find_unit(j.distal);
  const SensorModel model;
  const Pose p = g.relative_pose(a);
  const Eigen::Vector3d b1 = kEarthInS1, b2 = p.R.transpose() * kEarthInS1;
  const int rotations = j.dof == 2 ? 3 : 1, k = rotations + (shared ? 3 : 6);
  const double h = 1e-4;  // degrees and µT
  auto at = [&](int col, double d) {
    Angles x = a;
    double twist = 0.0;
    Eigen::Vector3d x1 = b1, x2 = b2;
    if (col == 0) x.theta_deg += d;
    else if (col == 1 && rotations == 3) x.phi_deg += d;
    else if (col == 2 && rotations == 3) twist += d;
    else if (col < rotations + 3) x1[col - rotations] += d;
    else x2[col - rotations - 3] += d;
    return readings(rig, g, x, twist, x1, x2, shared);
  };
  const Eigen::VectorXd b0 = readings(rig, g, a, 0.0, b1, b2, shared);
  Eigen::MatrixXd J(b0.size(), k);
  for (int c = 0; c < k; ++c) J.col(c) = (at(c, h) - at(c, -h)) / (2 * h);
  J.leftCols(rotations) *= rad2deg(1.0);  // per rad
  Eigen::VectorXd w(b0.size());
  size_t row = 0;
  for (const Unit* u : {&u1, &u2}) {
    const bool prox = u == &u1;
    const Magnet& partner = prox ? u2.magnet : u1.magnet;
    for (const auto& s : u->sensors_mm) {
      const Eigen::Vector3d total = joint_model_field(partner, partner.octupole_mm2(), prox, p, s, nullptr, nullptr) +
                                    physics::MultipoleField::field(u->magnet.position_mm, u->magnet.moment(), s,
                                                                   u->magnet.octupole_mm2());
      const double sigma = model.sigma_uT(total.norm());
      for (int ax = 0; ax < 3; ++ax) w[row + ax] = model.axis_clipped(total, ax) ? 0.0 : 1.0 / (sigma * sigma);
      row += 3;
    }
  }
  const Eigen::MatrixXd C = (J.transpose() * w.asDiagonal() * J).inverse();
  return {rad2deg(std::sqrt(C(0, 0))), rotations == 3 ? rad2deg(std::sqrt(C(1, 1))) : 0.0};
}

TEST(Crlb, TheJointModelsBoundsFallBelowTheFreeOneAndMatchTheirOwnDerivation) {
  const Rig rig = load_rig(test::source_path("config/rigs/elbow.yaml"));
  const Joint& j = rig.joints[0];
  const Unit& u1 = *rig.find_unit(j.proximal);
  const Unit& u2 = *rig.find_unit(j.distal);
  const JointGeometry g = default_geometry(rig).at(j.id);
  const SensorModel model;
  double s2[3] = {0, 0, 0};
  int n = 0;
  for (double theta = 0; theta <= 120; theta += 10, ++n) {
    const Pose truth = g.relative_pose({theta, 0});
    const JointTruth jt{&g, {theta, 0}, kEarthInS1};
    const AngleBound free = joint_angle_crlb(u1, u2, j, truth, model);
    const AngleBound same = joint_angle_crlb(u1, u2, j, truth, model, BoundModel::kFree, jt);
    const AngleBound joint = joint_angle_crlb(u1, u2, j, truth, model, BoundModel::kJoint, jt);
    const AngleBound field = joint_angle_crlb(u1, u2, j, truth, model, BoundModel::kJointField, jt);
    ASSERT_TRUE(free.observable && joint.observable && field.observable) << theta;
    EXPECT_EQ(same.sigma_theta_deg, free.sigma_theta_deg);
    EXPECT_LT(joint.sigma_theta_deg, free.sigma_theta_deg) << theta;
    EXPECT_LT(field.sigma_theta_deg, joint.sigma_theta_deg) << theta;
    EXPECT_NEAR(joint.sigma_theta_deg, bound_by_differences(rig, g, {theta, 0}, false).first,
                1e-3 * joint.sigma_theta_deg) << theta;
    EXPECT_NEAR(field.sigma_theta_deg, bound_by_differences(rig, g, {theta, 0}, true).first,
                1e-3 * field.sigma_theta_deg) << theta;
    s2[0] += free.sigma_theta_deg * free.sigma_theta_deg;
    s2[1] += joint.sigma_theta_deg * joint.sigma_theta_deg;
    s2[2] += field.sigma_theta_deg * field.sigma_theta_deg;
  }
  std::printf("crlb of the canonical elbow over 0-120 deg, RMS: free %.3f, joint %.3f, joint+field %.3f deg\n",
              std::sqrt(s2[0] / n), std::sqrt(s2[1] / n), std::sqrt(s2[2] / n));
}

TEST(Crlb, ABallJointsModelsLowerBothAngles) {
  const Rig rig = load_rig(test::source_path("config/rigs/shoulder.yaml"));
  const Joint& j = rig.joints[0];
  const JointGeometry g = default_geometry(rig).at(j.id);
  for (const Angles a : {Angles{20, 30}, Angles{45, -60}, Angles{70, 120}}) {
    const Pose truth = g.relative_pose(a);
    const JointTruth jt{&g, a, kEarthInS1};
    const AngleBound free = joint_angle_crlb(*rig.find_unit(j.proximal), *rig.find_unit(j.distal), j, truth, {});
    const AngleBound joint = joint_angle_crlb(*rig.find_unit(j.proximal), *rig.find_unit(j.distal), j, truth, {},
                                              BoundModel::kJoint, jt);
    const AngleBound field = joint_angle_crlb(*rig.find_unit(j.proximal), *rig.find_unit(j.distal), j, truth, {},
                                              BoundModel::kJointField, jt);
    EXPECT_LT(joint.sigma_theta_deg, free.sigma_theta_deg) << a.theta_deg;
    EXPECT_LT(joint.sigma_phi_deg, free.sigma_phi_deg) << a.theta_deg;
    EXPECT_LE(field.sigma_theta_deg, joint.sigma_theta_deg) << a.theta_deg;
    EXPECT_LE(field.sigma_phi_deg, joint.sigma_phi_deg) << a.theta_deg;
    // The ball's model is its centre: its twist is one more unknown.
    for (const auto& [bound, shared] : {std::pair{joint, false}, std::pair{field, true}}) {
      const auto [theta, phi] = bound_by_differences(rig, g, a, shared);
      EXPECT_NEAR(bound.sigma_theta_deg, theta, 1e-3 * theta) << a.theta_deg << " " << shared;
      EXPECT_NEAR(bound.sigma_phi_deg, phi, 1e-3 * phi) << a.theta_deg << " " << shared;
    }
  }
}

}  // namespace
}  // namespace magdot::tracking

namespace magdot::tracking {
namespace {

// The bound's covariance is the information's inverse: a full, ill-scaled
// information (as the solve's JᵀJ is: rad, mm and µT side by side).
TEST(Crlb, TheBoundsCovarianceInvertsTheInformation) {
  const Rig rig = load_rig(test::source_path("config/rigs/elbow.yaml"));
  std::mt19937 rng(4);
  std::normal_distribution<double> n01;
  Eigen::Matrix<double, 12, 30> J;
  for (int i = 0; i < 12; ++i)
    for (int k = 0; k < 30; ++k) J(i, k) = n01(rng) * std::pow(10.0, i % 4);
  const Eigen::Matrix<double, 12, 12> F = J * J.transpose();
  const AngleBound b = angle_bound(rig.joints[0], {rot_z(200.0), Eigen::Vector3d(-20, 45, 1)}, F);
  ASSERT_TRUE(b.observable);
  EXPECT_LT((b.covariance * F - Eigen::Matrix<double, 12, 12>::Identity()).cwiseAbs().maxCoeff(), 1e-9);
  // A direction the information does not see is no bound.
  Eigen::Matrix<double, 12, 12> singular = F;
  singular.row(5).setZero();
  singular.col(5).setZero();
  EXPECT_FALSE(angle_bound(rig.joints[0], {rot_z(200.0), Eigen::Vector3d(-20, 45, 1)}, singular).observable);
}

}  // namespace
}  // namespace magdot::tracking
