#include "common/geometry.h"

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>

namespace magdot {

double wrap_deg(double d) {
  d = std::fmod(d, 360.0);
  if (d <= -180.0) d += 360.0;
  if (d > 180.0) d -= 360.0;
  return d;
}

Eigen::Matrix3d rot_x(double deg) {
  return Eigen::AngleAxisd(deg2rad(deg), Eigen::Vector3d::UnitX()).toRotationMatrix();
}
Eigen::Matrix3d rot_y(double deg) {
  return Eigen::AngleAxisd(deg2rad(deg), Eigen::Vector3d::UnitY()).toRotationMatrix();
}
Eigen::Matrix3d rot_z(double deg) {
  return Eigen::AngleAxisd(deg2rad(deg), Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Eigen::Matrix3d rot_vec(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-300) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Vector3d rot_log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

double angle_between_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return rad2deg(std::atan2(a.cross(b).norm(), a.dot(b)));
}

double rotation_between_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return rad2deg(rot_log(a.transpose() * b).norm());
}

Eigen::Matrix3d mean_rotation(const std::vector<Eigen::Matrix3d>& Rs) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (const auto& R : Rs) sum += R;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

Eigen::Vector3d rpy_deg(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  // At pitch ±90° only roll − yaw (or roll + yaw) is defined: yaw is 0.
  if (std::abs(R(2, 0)) > 1.0 - 1e-12)
    return {rad2deg(std::atan2(-R(1, 2), R(1, 1))), rad2deg(pitch), 0.0};
  return {rad2deg(std::atan2(R(2, 1), R(2, 2))), rad2deg(pitch), rad2deg(std::atan2(R(1, 0), R(0, 0)))};
}

double hinge_angle_deg(const Eigen::Matrix3d& R12) {
  // Rotation of S2 about z of S1: the angle of S2's x axis in S1's x-y plane.
  return wrap_deg(rad2deg(std::atan2(R12(1, 0), R12(0, 0))) - 180.0);
}

Angles ball_angles_deg(const Eigen::Vector3d& v) {
  const Eigen::Vector3d u = v.normalized();
  return {rad2deg(std::acos(std::clamp(u.z(), -1.0, 1.0))), rad2deg(std::atan2(u.y(), u.x()))};
}

}  // namespace magdot
