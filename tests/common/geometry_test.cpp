// The angles between directions and between rotations (common/geometry.h),
// against rotations made to measure.
#include "common/geometry.h"

#include <gtest/gtest.h>

#include <random>

namespace magdot {
namespace {

TEST(Geometry, TheAngleBetweenTwoDirectionsIsTheTurnBetweenThem) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1), turn(0, 180), length(0.1, 10);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d a = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const Eigen::Vector3d across = a.cross(Eigen::Vector3d(u(rng), u(rng), u(rng))).normalized();
    const double deg = turn(rng);
    const Eigen::Vector3d b = rot_vec(deg2rad(deg) * across) * a;
    // Lengths do not matter, nor the order.
    EXPECT_NEAR(angle_between_deg(length(rng) * a, length(rng) * b), deg, 1e-9);
    EXPECT_NEAR(angle_between_deg(b, a), deg, 1e-9);
  }
  // Near 0° and 180°, where acos of the cosine loses half its digits.
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  for (double deg : {1e-7, 1e-4, 180.0 - 1e-7}) {
    const Eigen::Vector3d b = rot_z(deg) * x;
    EXPECT_NEAR(angle_between_deg(x, b), deg, 1e-12) << deg;
  }
  EXPECT_EQ(angle_between_deg(x, x), 0.0);
}

TEST(Geometry, TheRotationBetweenTwoRotationsIsTheTurnFromOneToTheOther) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(-1, 1), turn(0, 179);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Matrix3d a = rot_vec(Eigen::Vector3d(u(rng), u(rng), u(rng)) * 3.0);
    const double deg = turn(rng);
    const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const Eigen::Matrix3d b = a * rot_vec(deg2rad(deg) * axis);
    EXPECT_NEAR(rotation_between_deg(a, b), deg, 1e-8);
    EXPECT_NEAR(rotation_between_deg(b, a), deg, 1e-8);
  }
  EXPECT_NEAR(rotation_between_deg(rot_x(30), rot_x(30)), 0.0, 1e-12);
}

}  // namespace
}  // namespace magdot
