#include "tracking/joint_model.h"

#include <cmath>

#include "common/physics/multipole_field.h"

namespace magdot::tracking {

Eigen::Matrix3d right_jacobian(const Eigen::Vector3d& w) {
  const double a = w.norm();
  const Eigen::Matrix3d W = skew(w);
  if (a < 1e-6) return Eigen::Matrix3d::Identity() - 0.5 * W;
  return Eigen::Matrix3d::Identity() - (1 - std::cos(a)) / (a * a) * W + (a - std::sin(a)) / (a * a * a) * W * W;
}

Eigen::Vector3d joint_model_field(const Magnet& partner, double c, bool on_proximal, const Pose& p,
                                  const Eigen::Vector3d& sensor, Eigen::Matrix3d* d_rot,
                                  Eigen::Matrix3d* d_t) {
  Eigen::Vector3d pos, mom;
  if (on_proximal) {
    pos = p.apply(partner.position_mm);
    mom = p.R * partner.moment();
  } else {
    pos = p.R.transpose() * (partner.position_mm - p.t);
    mom = p.R.transpose() * partner.moment();
  }
  if (!d_rot && !d_t) return physics::MultipoleField::field(pos, mom, sensor, c);
  Eigen::Matrix3d Jp, Jm;
  const Eigen::Vector3d b = physics::MultipoleField::field(pos, mom, sensor, c, &Jp, &Jm);
  if (on_proximal) {
    // δ(R v) = −R [v]× δω.
    if (d_rot) *d_rot = -(Jp * p.R * skew(partner.position_mm) + Jm * p.R * skew(partner.moment()));
    if (d_t) *d_t = Jp;
  } else {
    // δ(Rᵀ v) = [Rᵀ v]× δω.
    if (d_rot) *d_rot = Jp * skew(pos) + Jm * skew(mom);
    if (d_t) *d_t = -Jp * p.R.transpose();
  }
  return b;
}

}  // namespace magdot::tracking
