#include "tracking/node/tracking_msgs.h"

#include <limits>

#include "dds/convert.h"

namespace magdot::dds {

msg::JointAngles joint_angles_msg(const Joint& j, double t_s, const tracking::JointEstimate& e, uint64_t session,
                                 uint64_t seq) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  check_id(j.id);
  msg::JointAngles m;
  m.joint(j.id);
  m.session(session);
  m.seq(seq);
  m.stamp_ns(to_stamp_ns(t_s));
  m.dof(static_cast<uint8_t>(j.dof));
  m.theta_deg(e.angles.theta_deg);
  m.phi_deg(j.dof == 2 ? e.angles.phi_deg : kNaN);
  m.sigma_theta_deg(e.sigma.sigma_theta_deg);
  m.sigma_phi_deg(j.dof == 2 ? e.sigma.sigma_phi_deg : kNaN);
  m.quality(e.quality);
  return m;
}

msg::MagnetPose magnet_pose_msg(const std::string& observer, const std::string& target, double t_s,
                                const tracking::MagnetEstimate& e) {
  check_id(observer);
  check_id(target);
  msg::MagnetPose m;
  m.observer(observer);
  m.target(target);
  m.stamp_ns(to_stamp_ns(t_s));
  for (int i = 0; i < 3; ++i) {
    m.position_mm()[i] = e.position_mm[i];
    m.moment_dir()[i] = e.moment_dir[i];
    m.background_uT()[i] = e.background_uT[i];
  }
  m.moment_Am2(e.moment_Am2);
  const int idx[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
  for (int k = 0; k < 6; ++k) m.position_cov_mm2()[k] = e.position_cov_mm2(idx[k][0], idx[k][1]);
  m.residual_uT(e.residual_uT);
  m.iterations(static_cast<uint32_t>(e.iterations));
  m.valid(true);
  return m;
}

std::vector<msg::MagnetPose> magnet_pose_msgs(const Rig& rig, const Joint& j, double t_s,
                                              const tracking::JointEstimate& e) {
  std::vector<msg::MagnetPose> out;
  const Pose views[2] = {e.s2_in_s1, e.s2_in_s1.inverse()};  // partner's frame in the observer's
  const std::optional<tracking::MagnetEstimate>* seen[2] = {&e.seen_by_proximal, &e.seen_by_distal};
  const std::string observer[2] = {j.proximal, j.distal}, target[2] = {j.distal, j.proximal};
  for (int k = 0; k < 2; ++k) {
    if (*seen[k]) {
      out.push_back(magnet_pose_msg(observer[k], target[k], t_s, **seen[k]));
      continue;
    }
    const Magnet& m = rig.find_unit(target[k])->magnet;
    tracking::MagnetEstimate est;
    est.position_mm = views[k].R * m.position_mm + views[k].t;
    est.moment_dir = views[k].R * m.moment_dir;
    est.moment_Am2 = m.moment_Am2;
    est.background_uT.setConstant(std::numeric_limits<double>::quiet_NaN());
    est.position_cov_mm2.setConstant(std::numeric_limits<double>::quiet_NaN());
    est.residual_uT = std::numeric_limits<double>::quiet_NaN();
    out.push_back(magnet_pose_msg(observer[k], target[k], t_s, est));
  }
  return out;
}

}  // namespace magdot::dds
