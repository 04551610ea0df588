#pragma once
// Rotations, poses and the joint angles of SPEC §2.
#include <vector>
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace magdot {

constexpr double kPi = 3.14159265358979323846;
inline double deg2rad(double d) { return d * kPi / 180.0; }
inline double rad2deg(double r) { return r * 180.0 / kPi; }
// Wraps to (−180°, 180°].
double wrap_deg(double d);

Eigen::Matrix3d rot_x(double deg);
Eigen::Matrix3d rot_y(double deg);
Eigen::Matrix3d rot_z(double deg);
// Roll, pitch and yaw (degrees) of R = Rz(yaw) Ry(pitch) Rx(roll), the
// rig's `*_rpy_deg` and URDF's convention; pitch in [−90°, 90°].
Eigen::Vector3d rpy_deg(const Eigen::Matrix3d& R);
// Rotation by |w| radians about w (the exponential map of so(3)).
Eigen::Matrix3d rot_vec(const Eigen::Vector3d& w);
// The cross-product matrix: skew(v) x = v × x.
Eigen::Matrix3d skew(const Eigen::Vector3d& v);
// rot_vec's inverse, the logarithm: the rotation vector of R (|w| ≤ π).
Eigen::Vector3d rot_log(const Eigen::Matrix3d& R);
// The rotation nearest the mean of `Rs` (the chordal mean).
Eigen::Matrix3d mean_rotation(const std::vector<Eigen::Matrix3d>& Rs);
// The angle between two directions, in degrees; neither need be a unit
// vector. As atan2 of the sine and cosine it stays exact near 0° and 180°.
double angle_between_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b);
// The angle of the rotation that takes `a` to `b` (|rot_log(aᵀ b)|), in degrees.
double rotation_between_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

// A rigid transform: v(parent) = R · v(child) + t, t in mm.
struct Pose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Vector3d apply(const Eigen::Vector3d& v) const { return R * v + t; }
  Pose operator*(const Pose& o) const { return {R * o.R, R * o.t + t}; }
  Pose inverse() const { return {R.transpose(), -(R.transpose() * t)}; }
};

// SPEC §2, 1-DoF: R12 = Rz(θ + 180°), θ wrapped to (−180°, 180°].
double hinge_angle_deg(const Eigen::Matrix3d& R12);
// A joint's angles (SPEC §2), the one type for them everywhere: θ, and φ
// for 2-DoF joints (0 for a hinge).
struct Angles {
  double theta_deg = 0.0;
  double phi_deg = 0.0;
};

// SPEC §2, 2-DoF: v(S1) = R12 · v, θ = acos(v_z), φ = atan2(v_y, v_x).
Angles ball_angles_deg(const Eigen::Vector3d& limb_in_proximal);

}  // namespace magdot
