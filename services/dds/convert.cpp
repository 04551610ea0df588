#include "dds/convert.h"

#include <cmath>
#include <chrono>
#include <filesystem>
#include <random>
#include <limits>
#include <vector>

#include "common/error.h"
#include "common/limits.h"
#include "dds/node.h"

namespace magdot::dds {
static_assert(msg::MAX_ID_LENGTH == limits::kMaxIdLength, "the IDL's id bound is limits::kMaxIdLength");
static_assert(msg::MAX_SENSORS == kMaxSensorsPerUnit, "the IDL's sensor bound is kMaxSensorsPerUnit");

void check_id(const std::string& id) {
  if (id.size() > limits::kMaxIdLength)
    fail("", 0, "id", "'" + id + "' is longer than the " + std::to_string(limits::kMaxIdLength) +
                          " characters a topic carries");
}

namespace {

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
  const std::string longer = " is longer than " + std::to_string(limits::kMaxIdLength) + " characters";
  for (const auto& u : rig.units)
    if (u.id.size() > limits::kMaxIdLength) fail(rig.source, 0, "units", "id '" + u.id + "'" + longer);
  for (const auto& j : rig.joints)
    if (j.id.size() > limits::kMaxIdLength) fail(rig.source, 0, "joints", "id '" + j.id + "'" + longer);
}

std::string rig_name(const Rig& rig) {
  return std::filesystem::path(rig.source).stem().string().substr(0, limits::kMaxIdLength);
}

int64_t wall_clock_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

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

}  // namespace magdot::dds
