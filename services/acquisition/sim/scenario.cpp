#include "acquisition/sim/scenario.h"

#include <algorithm>
#include <cmath>

#include "common/csv.h"
#include "common/error.h"
#include "common/limits.h"

namespace magdot::sim {

double TemperatureProfile::at(double t) const {
  switch (kind) {
    case Kind::kConstant:
      return from_C;
    case Kind::kRamp: {
      const double u = duration_s > 0 ? std::clamp((t - start_s) / duration_s, 0.0, 1.0) : 1.0;
      return from_C + u * (to_C - from_C);
    }
    case Kind::kWarmup:
      return t < start_s ? from_C : to_C - (to_C - from_C) * std::exp(-(t - start_s) / tau_s);
  }
  return from_C;
}

Eigen::Vector3d MovingDipole::position(double t) const {
  size_t i = 1;
  while (i < path.size() && path[i].t_s < t) ++i;
  if (i >= path.size()) return path.back().position_mm;
  const Waypoint &a = path[i - 1], &b = path[i];
  const double u = b.t_s > a.t_s ? std::clamp((t - a.t_s) / (b.t_s - a.t_s), 0.0, 1.0) : 1.0;
  return a.position_mm + u * (b.position_mm - a.position_mm);
}

Pose RoomMotion::root_pose(double t) const {
  const double walk = radius_mm > 0 ? speed_mm_s * t / radius_mm : 0.0;  // radians along the circle
  const double yaw = walk + deg2rad(yaw_rate_deg_s * t);
  Pose p;
  p.R = rot_z(rad2deg(yaw));
  p.t = {radius_mm * std::sin(walk), radius_mm * (1 - std::cos(walk)), 0.0};
  return p;
}

namespace {

double positive(const YamlContext& y, const YAML::Node& parent, const char* name,
                const std::string& key, double fallback) {
  const double v = y.number_or(parent, name, key, fallback);
  if (!(v > 0)) y.fail(parent[name], key, "must be > 0");
  return v;
}

double non_negative(const YamlContext& y, const YAML::Node& parent, const char* name,
                    const std::string& key, double fallback) {
  const double v = y.number_or(parent, name, key, fallback);
  if (v < 0) y.fail(parent[name], key, "must be >= 0");
  return v;
}

TemperatureProfile parse_temperature(const YamlContext& y, const YAML::Node& n, const std::string& k) {
  y.check_keys(n, k, {"profile", "value_C", "from_C", "to_C", "start_s", "duration_s", "tau_s"});
  TemperatureProfile t;
  const std::string prof = n["profile"] ? y.string(n["profile"], k + ".profile") : "constant";
  if (prof == "constant") {
    t.kind = TemperatureProfile::Kind::kConstant;
    t.from_C = t.to_C = y.number_or(n, "value_C", k + ".value_C", kThermalReference_C);
  } else if (prof == "ramp" || prof == "warmup") {
    t.kind = prof == "ramp" ? TemperatureProfile::Kind::kRamp : TemperatureProfile::Kind::kWarmup;
    t.from_C = y.number(y.child(n, "from_C", k + ".from_C"), k + ".from_C");
    t.to_C = y.number(y.child(n, "to_C", k + ".to_C"), k + ".to_C");
    t.start_s = non_negative(y, n, "start_s", k + ".start_s", 0.0);
    t.duration_s = non_negative(y, n, "duration_s", k + ".duration_s", 0.0);
    t.tau_s = positive(y, n, "tau_s", k + ".tau_s", 300.0);
  } else {
    y.fail(n["profile"], k + ".profile", "must be constant, ramp or warmup (got '" + prof + "')");
  }
  for (double v : {t.from_C, t.to_C})
    if (v < -40 || v > 125) y.fail(n, k, "temperature outside the MLX90393's -40..125 °C");
  return t;
}

// kinematics: defaults for every joint of the rig, overridden per joint.
void parse_kinematics(const YamlContext& y, const YAML::Node& root, const Rig& rig, Scenario& s) {
  s.geometry = default_geometry(rig);
  if (const YAML::Node kin = root["kinematics"]) {
    if (!kin.IsMap()) y.fail(kin, "kinematics", "expected a mapping of joint ids");
    for (const auto& kv : kin) {
      const std::string jid = kv.first.Scalar();
      const std::string k = "kinematics." + jid;
      if (!rig.find_joint(jid)) y.fail(kv.first, k, "unknown joint '" + jid + "' (not in the rig)");
      y.check_keys(kv.second, k, {"D_mm", "h_mm", "twist_deg", "skin_slope", "skin_axis"});
      JointGeometry& g = s.geometry[jid];
      g.D_mm = positive(y, kv.second, "D_mm", k + ".D_mm", g.D_mm);
      g.h_mm = non_negative(y, kv.second, "h_mm", k + ".h_mm", g.h_mm);
      g.twist_deg = y.number_or(kv.second, "twist_deg", k + ".twist_deg", 0.0);
      g.skin_slope = y.number_or(kv.second, "skin_slope", k + ".skin_slope", 0.0);
      if (kv.second["skin_axis"]) {
        g.skin_axis = y.vec3(kv.second["skin_axis"], k + ".skin_axis");
        if (g.skin_axis.norm() < 1e-9) y.fail(kv.second["skin_axis"], k + ".skin_axis", "zero vector");
      }
    }
  }
}

// motions, one per joint of the rig (a joint left out holds still), and the
// duration they set unless duration_s does.
void parse_motions(const YamlContext& y, const YAML::Node& root, const Rig& rig, Scenario& s) {
  const YAML::Node motions = y.child(root, "motions", "motions");
  if (!motions.IsMap()) y.fail(motions, "motions", "expected a mapping of joint ids");
  unsigned long n = 0;
  for (const auto& kv : motions) {
    const std::string jid = kv.first.Scalar();
    const Joint* j = rig.find_joint(jid);
    if (!j) y.fail(kv.first, "motions." + jid, "unknown joint '" + jid + "' (not in the rig)");
    s.motions[jid] = parse_motion(y, kv.second, "motions." + jid, j->dof, s.seed * 1000003 + (++n));
  }
  for (const auto& j : rig.joints)
    if (!s.motions.count(j.id)) s.motions[j.id] = JointMotion({}, {});
  double longest = 0;
  for (const auto& [id, m] : s.motions) longest = std::max(longest, m.duration_s());
  s.duration_s = root["duration_s"] ? y.seconds(root["duration_s"], "duration_s") : longest;
  if (!(s.duration_s > 0)) y.fail(root, "duration_s", "missing, and the motions have no length");
  if (s.duration_s > limits::kMaxDuration_s)
    y.fail(root, "duration_s", "the motions last " + format_double(longest) + " s, more than the " +
                                   format_double(limits::kMaxDuration_s) + " s a scenario may");
}

// sensor_errors: the magnitudes each sensor draws its errors from.
void parse_sensor_errors(const YamlContext& y, const YAML::Node& root, const Rig& rig, Scenario& s) {
  if (const YAML::Node e = root["sensor_errors"]) {
    y.check_keys(e, "sensor_errors",
                 {"gain_sigma", "cross_sigma", "offset_sigma_uT", "k_mean_per_C", "k_sigma_per_C", "temp_noise_C"});
    SensorErrors& se = s.errors;
    se.gain_sigma = non_negative(y, e, "gain_sigma", "sensor_errors.gain_sigma", se.gain_sigma);
    se.cross_sigma = non_negative(y, e, "cross_sigma", "sensor_errors.cross_sigma", se.cross_sigma);
    se.offset_sigma_uT = non_negative(y, e, "offset_sigma_uT", "sensor_errors.offset_sigma_uT", se.offset_sigma_uT);
    se.k_mean_per_C = y.number_or(e, "k_mean_per_C", "sensor_errors.k_mean_per_C", se.k_mean_per_C);
    se.k_sigma_per_C = non_negative(y, e, "k_sigma_per_C", "sensor_errors.k_sigma_per_C", se.k_sigma_per_C);
    se.temp_noise_C = non_negative(y, e, "temp_noise_C", "sensor_errors.temp_noise_C", se.temp_noise_C);
  }
}

// skin: the units remounted on the skin at given times.
void parse_skin(const YamlContext& y, const YAML::Node& root, const Rig& rig, Scenario& s) {
  if (const YAML::Node sk = root["skin"]) {
    y.check_keys(sk, "skin", {"remount_deg", "remount_mm", "remount_times_s"});
    s.remount_deg = non_negative(y, sk, "remount_deg", "skin.remount_deg", 0.0);
    s.remount_mm = non_negative(y, sk, "remount_mm", "skin.remount_mm", 0.0);
    if (const YAML::Node rt = sk["remount_times_s"]) {
      if (!rt.IsSequence()) y.fail(rt, "skin.remount_times_s", "expected a list of times");
      for (size_t i = 0; i < rt.size(); ++i)
        s.remount_times_s.push_back(y.number(rt[i], "skin.remount_times_s[" + std::to_string(i) + "]"));
      std::sort(s.remount_times_s.begin(), s.remount_times_s.end());
    }
  }
}

// interference: moving dipoles, steps of the background field, iron objects.
void parse_interference(const YamlContext& y, const YAML::Node& root, const Rig& rig, Scenario& s) {
  if (const YAML::Node in = root["interference"]) {
    if (!in.IsSequence()) y.fail(in, "interference", "expected a list");
    for (size_t i = 0; i < in.size(); ++i) {
      const YAML::Node& item = in[i];
      const std::string k = "interference[" + std::to_string(i) + "]";
      if (!item.IsMap() || item.size() != 1) y.fail(item, k, "expected one of dipole, field_step, iron");
      const std::string type = item.begin()->first.Scalar();
      const YAML::Node p = item.begin()->second;
      const std::string kk = k + "." + type;
      if (type == "dipole") {
        y.check_keys(p, kk, {"moment_Am2", "path"});
        MovingDipole d;
        d.moment_Am2 = y.vec3(y.child(p, "moment_Am2", kk + ".moment_Am2"), kk + ".moment_Am2");
        const YAML::Node path = y.child(p, "path", kk + ".path");
        if (!path.IsSequence() || path.size() == 0) y.fail(path, kk + ".path", "expected a list of [t_s, x_mm, y_mm, z_mm]");
        for (size_t w = 0; w < path.size(); ++w) {
          const std::string wk = kk + ".path[" + std::to_string(w) + "]";
          if (!path[w].IsSequence() || path[w].size() != 4) y.fail(path[w], wk, "expected [t_s, x_mm, y_mm, z_mm]");
          MovingDipole::Waypoint wp{y.number(path[w][0], wk), {}};
          for (int c = 0; c < 3; ++c) wp.position_mm[c] = y.number(path[w][c + 1], wk);
          if (!d.path.empty() && wp.t_s < d.path.back().t_s) y.fail(path[w], wk, "waypoints must be in time order");
          d.path.push_back(wp);
        }
        s.dipoles.push_back(d);
      } else if (type == "field_step") {
        y.check_keys(p, kk, {"t_s", "delta_uT"});
        FieldStep f;
        f.t_s = non_negative(y, p, "t_s", kk + ".t_s", 0.0);
        f.delta_uT = y.vec3(y.child(p, "delta_uT", kk + ".delta_uT"), kk + ".delta_uT");
        s.steps.push_back(f);
      } else if (type == "iron") {
        y.check_keys(p, kk, {"position_mm", "alpha_Am2_per_uT"});
        IronObject o;
        o.position_mm = y.vec3(y.child(p, "position_mm", kk + ".position_mm"), kk + ".position_mm");
        o.alpha_Am2_per_uT = non_negative(y, p, "alpha_Am2_per_uT", kk + ".alpha_Am2_per_uT", 0.0);
        s.iron.push_back(o);
      } else {
        y.fail(item, k, "unknown interference '" + type + "' (dipole, field_step, iron)");
      }
    }
  }
}

// room: the body walking and turning in the room's field.
void parse_room(const YamlContext& y, const YAML::Node& root, const Rig& rig, Scenario& s) {
  if (const YAML::Node r = root["room"]) {
    y.check_keys(r, "room", {"speed_mm_s", "radius_mm", "yaw_rate_deg_s"});
    s.room.speed_mm_s = non_negative(y, r, "speed_mm_s", "room.speed_mm_s", 0.0);
    s.room.radius_mm = positive(y, r, "radius_mm", "room.radius_mm", 2000.0);
    s.room.yaw_rate_deg_s = y.number_or(r, "yaw_rate_deg_s", "room.yaw_rate_deg_s", 0.0);
  }
}

// calibration: the recordings written beside the session.
void parse_calibration_recordings(const YamlContext& y, const YAML::Node& root, const Rig& rig, Scenario& s) {
  if (const YAML::Node c = root["calibration"]) {
    y.check_keys(c, "calibration", {"bias_s", "bias_temp_C", "thermal_s", "thermal_from_C", "thermal_to_C", "iron_s"});
    s.bias_s = y.seconds_or(c, "bias_s", "calibration.bias_s", s.bias_s);
    s.bias_temp_C = y.number_or(c, "bias_temp_C", "calibration.bias_temp_C", s.bias_temp_C);
    s.thermal_s = y.seconds_or(c, "thermal_s", "calibration.thermal_s", s.thermal_s);
    s.iron_s = y.seconds_or(c, "iron_s", "calibration.iron_s", s.iron_s);
    s.thermal_from_C = y.number_or(c, "thermal_from_C", "calibration.thermal_from_C", s.thermal_from_C);
    s.thermal_to_C = y.number_or(c, "thermal_to_C", "calibration.thermal_to_C", s.thermal_to_C);
  }
}

Scenario parse_scenario_document(const YAML::Node& root, const std::string& name, const Rig& rig) {
  YamlContext y(name);
  Scenario s;
  s.source = name;
  if (!root.IsMap()) fail(name, 0, "", "expected a mapping");
  y.check_keys(root, "",
               {"description", "seed", "rate_hz", "duration_s", "noise", "magnets", "kinematics",
                "motions", "temperature", "sensor_errors", "clock", "drop_probability",
                "earth_field_uT", "skin", "interference", "room", "calibration"});
  if (root["seed"]) {
    const long seed = y.integer(root["seed"], "seed", 0, 1L << 53);
    s.seed = static_cast<unsigned long>(seed);
  }
  s.rate_hz = positive(y, root, "rate_hz", "rate_hz", 16.0);
  if (s.rate_hz > 200) y.fail(root["rate_hz"], "rate_hz", "must be at most 200 Hz (the MLX90393 array's limit)");
  if (root["noise"]) s.noise = y.boolean(root["noise"], "noise");
  if (const YAML::Node m = root["magnets"]) {
    y.check_keys(m, "magnets", {"model", "moment_tolerance_pct", "direction_tolerance_deg", "position_tolerance_mm"});
    const std::string model = m["model"] ? y.string(m["model"], "magnets.model") : "cylinder";
    if (model != "cylinder" && model != "dipole")
      y.fail(m["model"], "magnets.model", "must be cylinder or dipole");
    s.cylinder_magnets = model == "cylinder";
    s.magnet_moment_pct = non_negative(y, m, "moment_tolerance_pct", "magnets.moment_tolerance_pct", 0.0);
    s.magnet_direction_deg = non_negative(y, m, "direction_tolerance_deg", "magnets.direction_tolerance_deg", 0.0);
    s.magnet_position_mm = non_negative(y, m, "position_tolerance_mm", "magnets.position_tolerance_mm", 0.0);
    if (s.magnet_moment_pct > 30) y.fail(m["moment_tolerance_pct"], "magnets.moment_tolerance_pct", "must be at most 30");
    if (s.magnet_direction_deg > 30)
      y.fail(m["direction_tolerance_deg"], "magnets.direction_tolerance_deg", "must be at most 30");
    if (s.magnet_position_mm > 5) y.fail(m["position_tolerance_mm"], "magnets.position_tolerance_mm", "must be at most 5");
  }
  parse_kinematics(y, root, rig, s);
  parse_motions(y, root, rig, s);
  if (const YAML::Node t = root["temperature"]) s.temperature = parse_temperature(y, t, "temperature");
  parse_sensor_errors(y, root, rig, s);
  if (const YAML::Node c = root["clock"]) {
    y.check_keys(c, "clock", {"offset_ms_sigma", "jitter_ms"});
    s.clock_offset_ms_sigma = non_negative(y, c, "offset_ms_sigma", "clock.offset_ms_sigma", 0.0);
    s.jitter_ms = non_negative(y, c, "jitter_ms", "clock.jitter_ms", 0.0);
  }
  s.drop_probability = non_negative(y, root, "drop_probability", "drop_probability", 0.0);
  if (s.drop_probability >= 1) y.fail(root["drop_probability"], "drop_probability", "must be below 1");
  if (root["earth_field_uT"]) s.earth_uT = y.vec3(root["earth_field_uT"], "earth_field_uT");
  parse_skin(y, root, rig, s);
  parse_interference(y, root, rig, s);
  parse_room(y, root, rig, s);
  parse_calibration_recordings(y, root, rig, s);
  return s;
}

}  // namespace

Scenario parse_scenario(const YAML::Node& root, const std::string& name, const Rig& rig) {
  return named_yaml_errors(name, [&] { return parse_scenario_document(root, name, rig); });
}

Scenario load_scenario(const std::string& path, const Rig& rig) {
  return parse_scenario(load_yaml_file(path), path, rig);
}

}  // namespace magdot::sim
