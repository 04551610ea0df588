#include "dds/convert.h"

#include <cmath>
#include <chrono>
#include <filesystem>
#include <random>
#include <limits>
#include <vector>

#include "common/error.h"
#include "dds/node.h"

namespace magdot::dds {
namespace {

// The IDL's bounded strings hold 32 characters; a longer id would be cut.
void check_id(const std::string& id) {
  if (id.size() > 32) fail("", 0, "id", "'" + id + "' is longer than the 32 characters a topic carries");
}

msg::UnitFrame frame_msg(const UnitFrame& f, uint64_t session, uint64_t seq) {
  check_id(f.unit);
  msg::UnitFrame m;
  m.unit(f.unit);
  m.session(session);
  m.seq(seq);
  m.stamp_ns(to_stamp_ns(f.t_s));
  m.readings().reserve(f.readings.size());
  for (const auto& r : f.readings) {
    msg::SensorReading s;
    s.sensor(static_cast<uint16_t>(r.sensor));
    s.bx_uT(static_cast<float>(r.b_uT.x()));
    s.by_uT(static_cast<float>(r.b_uT.y()));
    s.bz_uT(static_cast<float>(r.b_uT.z()));
    s.temp_C(static_cast<float>(r.temp_C));
    m.readings().push_back(s);
  }
  return m;
}

}  // namespace

void check_rig_fits(const Rig& rig) {
  if (rig.units.size() > static_cast<size_t>(kMaxInstances) || rig.joints.size() > static_cast<size_t>(kMaxInstances))
    fail(rig.source, 0, "units", "more than " + std::to_string(kMaxInstances) + " units or joints: a stream holds " +
                                      std::to_string(kMaxInstances) + " instances");
  for (const auto& u : rig.units)
    if (u.id.size() > 32) fail(rig.source, 0, "units", "id '" + u.id + "' is longer than 32 characters");
  for (const auto& j : rig.joints)
    if (j.id.size() > 32) fail(rig.source, 0, "joints", "id '" + j.id + "' is longer than 32 characters");
}

std::string rig_name(const Rig& rig) { return std::filesystem::path(rig.source).stem().string().substr(0, 32); }

int64_t to_stamp_ns(double t_s) { return std::llround(t_s * 1e9); }

uint64_t new_session_id() {
  std::random_device rd;
  const uint64_t id = (static_cast<uint64_t>(rd()) << 32) ^ rd() ^
                      static_cast<uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
  return id == 0 ? 1 : id;
}
double to_seconds(int64_t stamp_ns) { return static_cast<double>(stamp_ns) * 1e-9; }

msg::UnitFrame raw_frame_msg(const UnitFrame& f, uint64_t session, uint64_t seq, const SensorModel& model) {
  msg::UnitFrame m = frame_msg(f, session, seq);
  for (size_t i = 0; i < f.readings.size(); ++i) {
    bool clipped = false;
    for (int a = 0; a < 3; ++a) clipped = clipped || model.axis_clipped(f.readings[i].b_uT, a);
    m.readings()[i].clipped(clipped);
  }
  return m;
}

msg::UnitFrame calibrated_frame_msg(const UnitFrame& f, uint64_t session, uint64_t seq) {
  msg::UnitFrame m = frame_msg(f, session, seq);
  for (size_t i = 0; i < f.readings.size(); ++i) {
    auto& s = m.readings()[i];
    s.sigma_uT(static_cast<float>(f.readings[i].sigma_uT));
    s.clipped_axes(f.readings[i].clipped_axes);
    s.clipped(f.readings[i].clipped_axes != 0);
  }
  return m;
}

UnitFrame from_msg(const msg::UnitFrame& m, const Rig& rig, const std::string& topic) {
  UnitFrame f;
  f.unit = m.unit().to_string();
  f.t_s = to_seconds(m.stamp_ns());
  const Unit* u = rig.find_unit(f.unit);
  if (!u) fail(topic, 0, "unit", "unknown unit '" + f.unit + "' (not in " + rig.source + ")");
  std::vector<bool> seen(u->sensors_mm.size(), false);
  if (m.readings().size() > seen.size())
    fail(topic, 0, "readings", "unit " + f.unit + ": " + std::to_string(m.readings().size()) + " readings for its " +
                                   std::to_string(seen.size()) + " sensors");
  for (const auto& s : m.readings()) {
    const std::string where = "unit " + f.unit + " sensor " + std::to_string(s.sensor());
    if (s.sensor() >= seen.size())
      fail(topic, 0, "sensor", where + ": out of range (the unit has " + std::to_string(seen.size()) + ")");
    if (seen[s.sensor()]) fail(topic, 0, "sensor", where + ": repeated in one frame");
    seen[s.sensor()] = true;
    SensorReading r;
    r.sensor = s.sensor();
    r.b_uT = Eigen::Vector3d(s.bx_uT(), s.by_uT(), s.bz_uT());
    r.temp_C = s.temp_C();
    r.sigma_uT = s.sigma_uT();
    r.clipped_axes = s.clipped_axes();
    if (!r.b_uT.allFinite() || !std::isfinite(r.temp_C) || !std::isfinite(r.sigma_uT))
      fail(topic, 0, "readings", where + ": not a finite number");
    f.readings.push_back(r);
  }
  // A frame holds every sensor of its unit: a partial one would be tracked
  // on fewer sensors with nothing to say so.
  if (f.readings.size() != seen.size())
    fail(topic, 0, "readings", "unit " + f.unit + ": " + std::to_string(f.readings.size()) + " of its " +
                                   std::to_string(seen.size()) + " sensors in one frame");
  return f;
}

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
