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

PlacedMagnet place_partner(const Magnet& partner, double c, bool on_proximal, const Pose& p) {
  PlacedMagnet m;
  m.octupole_mm2 = c;
  const Eigen::Vector3d moment = partner.moment();
  if (on_proximal) {
    // At R p2 + t: δ(R v) = −R [v]× δω.
    m.position_mm = p.apply(partner.position_mm);
    m.moment = p.R * moment;
    m.position_by_rotation = -p.R * skew(partner.position_mm);
    m.moment_by_rotation = -p.R * skew(moment);
    m.position_by_translation.setIdentity();
  } else {
    // At Rᵀ (p1 − t): δ(Rᵀ v) = [Rᵀ v]× δω.
    m.position_mm = p.R.transpose() * (partner.position_mm - p.t);
    m.moment = p.R.transpose() * moment;
    m.position_by_rotation = skew(m.position_mm);
    m.moment_by_rotation = skew(m.moment);
    m.position_by_translation = -p.R.transpose();
  }
  return m;
}

Eigen::Vector3d placed_field(const PlacedMagnet& m, const Eigen::Vector3d& sensor, Eigen::Matrix3d* d_rot,
                             Eigen::Matrix3d* d_t) {
  if (!d_rot && !d_t) return physics::MultipoleField::field(m.position_mm, m.moment, sensor, m.octupole_mm2);
  Eigen::Matrix3d Jp, Jm;
  const Eigen::Vector3d b = physics::MultipoleField::field(m.position_mm, m.moment, sensor, m.octupole_mm2, &Jp, &Jm);
  if (d_rot) d_rot->noalias() = Jp * m.position_by_rotation + Jm * m.moment_by_rotation;
  if (d_t) d_t->noalias() = Jp * m.position_by_translation;
  return b;
}

Eigen::Vector3d joint_model_field(const Magnet& partner, double c, bool on_proximal, const Pose& p,
                                  const Eigen::Vector3d& sensor, Eigen::Matrix3d* d_rot,
                                  Eigen::Matrix3d* d_t) {
  return placed_field(place_partner(partner, c, on_proximal, p), sensor, d_rot, d_t);
}

}  // namespace magdot::tracking
