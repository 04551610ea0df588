// The canonical joint geometry (SPEC §2, common/kinematics.h): whatever the
// limb axis v of the distal unit, R12 v points at the angles the pose was
// made from, and the ball's centre stays where it is in both units.
#include "common/kinematics.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "common/geometry.h"

namespace magdot {
namespace {

TEST(JointGeometry, TheLimbAxisPointsAtTheAnglesWhateverItIs) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> theta(1, 170), phi(-179, 179), u(-1, 1);
  const std::vector<Eigen::Vector3d> axes = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d(-1, 0, 0),
                                             Eigen::Vector3d::UnitY(),
                                             Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()};
  for (const Eigen::Vector3d& v : axes) {
    JointGeometry g;
    g.dof = 2;
    g.limb_axis = v;
    for (int trial = 0; trial < 50; ++trial) {
      const Angles a{theta(rng), phi(rng)};
      const Pose p = g.relative_pose(a);
      const Angles got = ball_angles_deg(p.R * v);
      EXPECT_NEAR(got.theta_deg, a.theta_deg, 1e-9) << v.transpose();
      EXPECT_NEAR(wrap_deg(got.phi_deg - a.phi_deg), 0.0, 1e-9) << v.transpose();
      // The centre, fixed in S1, is the same point of S2 as at rest.
      const Pose rest = g.relative_pose({});
      EXPECT_LT((p.inverse().apply(g.centre()) - rest.inverse().apply(g.centre())).norm(), 1e-9);
    }
  }
}

}  // namespace
}  // namespace magdot
