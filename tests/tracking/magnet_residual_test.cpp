// The localiser's cost function (Eq. 13): its analytic Jacobians against
// central differences (Ceres' GradientChecker), for the fixed and the free
// moment and for the dipole with and without the octupole.
#include "tracking/magnet_residual.h"

#include <gtest/gtest.h>

#include "support/test_support.h"
#include "tracking/residual_check.h"

namespace magdot::tracking {
namespace {

struct Case {
  double scale;     // the fixed moment magnitude, or 1 for a free moment
  bool octupole;
};

class MagnetResidualJacobians : public ::testing::TestWithParam<Case> {};

TEST_P(MagnetResidualJacobians, AgreeWithCentralDifferences) {
  const Rig rig = load_rig(magdot::test::source_path("config/rigs/elbow.yaml"));
  const Unit& u = rig.units[0];
  const Magnet& partner = rig.units[1].magnet;
  const auto readings = test::readings_of(u);
  const MagnetResidual f(readings, GetParam().scale, GetParam().octupole ? partner.octupole_mm2() : 0.0);
  ASSERT_EQ(f.num_residuals(), 3 * static_cast<int>(u.sensors_mm.size()));
  // The magnet some 40 mm off the sensors; a direction, or a moment vector.
  const double p[3] = {12.0, 38.0, 25.0}, g[3] = {22.0, -6.0, 41.0};
  Eigen::Vector3d dir = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  if (GetParam().scale == 1.0) dir *= partner.moment_Am2;
  const double m[3] = {dir.x(), dir.y(), dir.z()};
  EXPECT_TRUE(test::jacobians_agree(f, {p, m, g}));
  EXPECT_FALSE(test::jacobians_agree(test::SpoiledJacobians(f), {p, m, g})) << "the check cannot fail";
}

INSTANTIATE_TEST_SUITE_P(Models, MagnetResidualJacobians,
                         ::testing::Values(Case{0.42, false}, Case{0.42, true}, Case{1.0, false}, Case{1.0, true}),
                         [](const auto& info) {
                           return std::string(info.param.scale == 1.0 ? "FreeMoment" : "FixedMoment") +
                                  (info.param.octupole ? "Octupole" : "Dipole");
                         });

}  // namespace
}  // namespace magdot::tracking
