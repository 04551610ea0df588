// The joint tracker's cost function: its analytic Jacobians (the joint
// model's through the right Jacobian of SO(3)) against central differences
// (Ceres' GradientChecker), on either unit, away from ω = 0 and at it, with
// and without the octupole.
#include "tracking/unit_residual.h"

#include <gtest/gtest.h>

#include "support/test_support.h"
#include "tracking/residual_check.h"

namespace magdot::tracking {
namespace {

struct Case {
  bool on_proximal;
  bool octupole;
  double omega_scale;  // 0: at the start rotation, where J_r = I
};

class UnitResidualJacobians : public ::testing::TestWithParam<Case> {};

TEST_P(UnitResidualJacobians, AgreeWithCentralDifferences) {
  const Rig rig = load_rig(magdot::test::source_path("config/rigs/elbow.yaml"));
  const Unit& side = rig.units[GetParam().on_proximal ? 0 : 1];
  const Magnet& partner = rig.units[GetParam().on_proximal ? 1 : 0].magnet;
  const auto readings = test::readings_of(side);
  const Eigen::Matrix3d R0 = rot_z(150.0) * rot_x(10.0) * rot_y(7.0);
  const UnitResidual f(readings, partner, GetParam().octupole ? partner.octupole_mm2() : 0.0, GetParam().on_proximal,
                       R0);
  const double s = GetParam().omega_scale;
  const double w[3] = {0.12 * s, -0.2 * s, 0.07 * s}, t[3] = {5.0, 46.0, -3.0}, g[3] = {-14.0, 8.0, 33.0};
  EXPECT_TRUE(test::jacobians_agree(f, {w, t, g}));
  EXPECT_FALSE(test::jacobians_agree(test::SpoiledJacobians(f), {w, t, g})) << "the check cannot fail";
}

INSTANTIATE_TEST_SUITE_P(Sides, UnitResidualJacobians,
                         ::testing::Values(Case{true, false, 1.0}, Case{false, false, 1.0}, Case{true, true, 1.0},
                                           Case{false, true, 1.0}, Case{true, false, 0.0}, Case{false, false, 0.0}),
                         [](const auto& info) {
                           return std::string(info.param.on_proximal ? "Proximal" : "Distal") +
                                  (info.param.octupole ? "Octupole" : "Dipole") +
                                  (info.param.omega_scale == 0.0 ? "AtStart" : "Turned");
                         });

}  // namespace
}  // namespace magdot::tracking
