// The SO(3) pieces of the joint model against finite differences: the right
// Jacobian (exp(ω + δ) = exp(ω) exp([J_r(ω) δ]×) to first order), and the
// field's Jacobians with respect to a right rotation increment and the
// translation, for a sensor on either unit.
#include "tracking/joint_model.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "support/test_support.h"

namespace magdot::tracking {
namespace {

Eigen::Vector3d log_so3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd a(R);
  return a.angle() * a.axis();
}

TEST(JointModel, RightJacobianMatchesTheExponentialMap) {
  constexpr double h = 1e-6;
  for (const Eigen::Vector3d& w : {Eigen::Vector3d(0.3, -0.4, 0.9), Eigen::Vector3d(1e-8, 0, 2e-8),
                                  Eigen::Vector3d(-2.0, 0.5, 0.1)}) {
    Eigen::Matrix3d numeric;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d d = Eigen::Vector3d::Unit(k) * h;
      numeric.col(k) = (log_so3(rot_vec(w).transpose() * rot_vec(w + d)) -
                        log_so3(rot_vec(w).transpose() * rot_vec(w - d))) / (2 * h);
    }
    EXPECT_LT((numeric - right_jacobian(w)).norm(), 1e-7) << w.transpose() << "\n" << numeric;
  }
}

TEST(JointModel, FieldJacobiansMatchFiniteDifferences) {
  const Rig rig = load_rig(test::source_path("config/rigs/elbow.yaml"));
  const Pose pose{rot_z(140.0) * rot_y(15.0), Eigen::Vector3d(4.0, 47.0, -2.0)};
  constexpr double h = 1e-6;
  for (const bool on_proximal : {true, false}) {
    const Magnet& partner = rig.units[on_proximal ? 1 : 0].magnet;
    const Eigen::Vector3d sensor = rig.units[on_proximal ? 0 : 1].sensors_mm[3];
    for (const double c : {0.0, partner.octupole_mm2()}) {
      Eigen::Matrix3d d_rot, d_t, num_rot, num_t;
      const Eigen::Vector3d b = joint_model_field(partner, c, on_proximal, pose, sensor, &d_rot, &d_t);
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d d = Eigen::Vector3d::Unit(k) * h;
        auto at = [&](const Pose& p) { return joint_model_field(partner, c, on_proximal, p, sensor, nullptr, nullptr); };
        num_rot.col(k) = (at({pose.R * rot_vec(d), pose.t}) - at({pose.R * rot_vec(-d), pose.t})) / (2 * h);
        num_t.col(k) = (at({pose.R, pose.t + d}) - at({pose.R, pose.t - d})) / (2 * h);
      }
      EXPECT_TRUE(b.allFinite());
      EXPECT_LT((num_rot - d_rot).norm(), 1e-6 * d_rot.norm()) << on_proximal << " c=" << c << "\n" << num_rot;
      EXPECT_LT((num_t - d_t).norm(), 1e-6 * d_t.norm()) << on_proximal << " c=" << c << "\n" << num_t;
    }
  }
}

}  // namespace
}  // namespace magdot::tracking
