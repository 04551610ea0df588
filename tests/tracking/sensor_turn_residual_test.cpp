// The sensors' turns in a bundle's cost function: its Jacobians, the inner
// function's and the turns', against central differences (Ceres'
// GradientChecker), and the check shown able to fail.
#include "tracking/sensor_turn_residual.h"

#include <gtest/gtest.h>

#include "support/test_support.h"
#include "tracking/magnet_bundle_residual.h"
#include "tracking/residual_check.h"

namespace magdot::tracking {
namespace {

TEST(SensorTurnResidual, JacobiansAgreeWithCentralDifferences) {
  const Rig rig = load_rig(magdot::test::source_path("config/rigs/elbow.yaml"));
  for (const bool prox : {true, false}) {
    const Unit& side = rig.units[prox ? 0 : 1];
    const Magnet& partner = rig.units[prox ? 1 : 0].magnet;
    const auto readings = test::readings_of(side);
    const std::vector<int> numbers = sensor_numbers(side, readings);
    ASSERT_EQ(numbers.size(), side.sensors_mm.size());
    for (size_t i = 0; i < numbers.size(); ++i) EXPECT_EQ(numbers[i], static_cast<int>(i));
    const int count = static_cast<int>(side.sensors_mm.size());
    const SensorTurnResidual f(
        std::make_unique<MagnetBundleResidual>(readings, partner, true, prox, rot_z(150.0) * rot_x(10.0)), readings,
        numbers, count);
    ASSERT_EQ(f.parameter_block_sizes().size(), 6u);
    EXPECT_EQ(f.parameter_block_sizes().back(), 3 * count);
    const Eigen::Vector3d m = partner.moment() * 1.02 + Eigen::Vector3d(0.003, -0.002, 0.001);
    const Eigen::Vector3d c = partner.position_mm + Eigen::Vector3d(0.3, -0.2, 0.25);
    const double w[3] = {0.12, -0.2, 0.07}, t[3] = {5.0, 46.0, -3.0}, g[3] = {-14.0, 8.0, 33.0};
    std::vector<double> turns(3 * count);
    for (size_t k = 0; k < turns.size(); ++k) turns[k] = 0.003 * std::sin(1.7 * static_cast<double>(k) + 0.4);
    const std::vector<const double*> x{w, t, g, m.data(), c.data(), turns.data()};
    EXPECT_TRUE(test::jacobians_agree(f, x, 1e-5)) << prox;
    EXPECT_FALSE(test::jacobians_agree(test::SpoiledJacobians(f), x, 1e-5)) << "the check cannot fail";
  }
}

// A sensor's turn ω takes its reading b back by ω × b in the residual, and
// off its calibration map S as exp(−[ω]×) S.
TEST(SensorTurnResidual, TurnsTheReadingBack) {
  const Rig rig = load_rig(magdot::test::source_path("config/rigs/elbow.yaml"));
  const Unit& side = rig.units[0];
  const Magnet& partner = rig.units[1].magnet;
  const auto readings = test::readings_of(side);
  const int count = static_cast<int>(side.sensors_mm.size());
  const double w[3] = {0.12, -0.2, 0.07}, t[3] = {5.0, 46.0, -3.0}, g[3] = {-14.0, 8.0, 33.0};
  const Eigen::Vector3d m = partner.moment(), c = partner.position_mm;
  const MagnetBundleResidual inner(readings, partner, true, true, Eigen::Matrix3d::Identity());
  const SensorTurnResidual f(std::make_unique<MagnetBundleResidual>(readings, partner, true, true,
                                                                    Eigen::Matrix3d::Identity()),
                             readings, sensor_numbers(side, readings), count);
  std::vector<double> turns(3 * count, 0.0);
  const Eigen::Vector3d turn(0.002, -0.001, 0.0015);
  for (int k = 0; k < 3; ++k) turns[3 * 4 + k] = turn[k];
  const double* x_inner[] = {w, t, g, m.data(), c.data()};
  const double* x[] = {w, t, g, m.data(), c.data(), turns.data()};
  std::vector<double> r0(inner.num_residuals()), r(f.num_residuals());
  ASSERT_TRUE(inner.Evaluate(x_inner, r0.data(), nullptr));
  ASSERT_TRUE(f.Evaluate(x, r.data(), nullptr));
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d got = Eigen::Map<const Eigen::Vector3d>(&r[3 * i]) - Eigen::Map<const Eigen::Vector3d>(&r0[3 * i]);
    const Eigen::Vector3d want = i == 4 ? Eigen::Vector3d(turn.cross(readings[i].b_uT).cwiseProduct(readings[i].inv_sigma))
                                        : Eigen::Vector3d::Zero();
    EXPECT_LT((got - want).norm(), 1e-12) << i;
  }
  // A sensor turned by ω reads its field b as S⁻¹ exp([ω]×) b.
  const Eigen::Matrix3d S = Eigen::Vector3d(1.01, 0.99, 1.0).asDiagonal();
  const Eigen::Vector3d b(30.0, -20.0, 45.0), raw = S.inverse() * rot_vec(turn) * b;
  EXPECT_LT((turned_back(S, turn) * raw - b).norm(), 1e-9);
  EXPECT_GT((S * raw - b).norm(), 0.01);
}

}  // namespace
}  // namespace magdot::tracking
