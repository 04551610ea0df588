#pragma once
// A simulation scenario (YAML): motions, temperature, sensor errors, clock,
// interference, room motion and the calibration recordings. Every random draw
// of a run comes from `seed`. Errors name the key.
#include <map>
#include <string>
#include <vector>

#include "common/kinematics.h"
#include "acquisition/sim/motion.h"
#include "common/rig.h"
#include "common/sensor_model.h"

namespace magdot::sim {

struct TemperatureProfile {
  enum class Kind { kConstant, kRamp, kWarmup } kind = Kind::kConstant;
  double from_C = kThermalReference_C;  // constant value, or start of ramp / warm-up
  double to_C = kThermalReference_C;
  double start_s = 0.0;
  double duration_s = 0.0;  // ramp length
  double tau_s = 300.0;     // warm-up time constant
  double at(double t_s) const;
};

// Per-sensor error magnitudes: each sensor draws its own gain/soft-iron
// matrix, offset and thermal coefficient k (per axis) from these.
struct SensorErrors {
  double gain_sigma = 0.01;       // diagonal of the gain matrix, relative
  double cross_sigma = 0.003;     // off-diagonal (soft iron, axis misalignment)
  double offset_sigma_uT = 5.0;
  double k_mean_per_C = -0.0012;  // sensitivity drift, 1/°C
  double k_sigma_per_C = 0.0005;
  double temp_noise_C = 0.05;     // on-chip thermometer noise
};

// A magnet moving along waypoints (world frame), e.g. a phone passing by:
// present from the first waypoint's time to the last's, straight between.
struct MovingDipole {
  struct Waypoint {
    double t_s;
    Eigen::Vector3d position_mm;
  };
  Eigen::Vector3d moment_Am2{0, 0, 5e-3};
  std::vector<Waypoint> path;  // in time order, at least one
  bool present(double t) const { return t >= path.front().t_s && t <= path.back().t_s; }
  Eigen::Vector3d position(double t) const;
};

struct FieldStep {  // a uniform field that switches on at t (world frame)
  double t_s = 0;
  Eigen::Vector3d delta_uT = Eigen::Vector3d::Zero();
};

struct IronObject {  // ferromagnetic object: an induced dipole m = α·B
  Eigen::Vector3d position_mm = Eigen::Vector3d::Zero();
  double alpha_Am2_per_uT = 0.0;
};

// The root of the body (or the single joint's proximal unit) walks a circle
// in the room, so the Earth field turns in the unit frames.
struct RoomMotion {
  double speed_mm_s = 0.0;
  double radius_mm = 2000.0;
  double yaw_rate_deg_s = 0.0;  // extra turning on the spot
  Pose root_pose(double t_s) const;
};

struct Scenario {
  std::string source;
  unsigned long seed = 1;
  double rate_hz = 16.0;
  double duration_s = 0.0;
  bool noise = true;          // false: no noise, quantisation or sensor errors
  bool cylinder_magnets = true;  // false: point dipoles (the sizes are the rig's)
  // Real magnets differ from the rig's: each unit's is drawn once, its
  // moment off by this σ (%), its direction tilted by this σ about each of
  // two axes across it (deg), its centre moved by this σ per axis (mm).
  double magnet_moment_pct = 0.0, magnet_direction_deg = 0.0, magnet_position_mm = 0.0;
  std::map<std::string, JointMotion> motions;     // per joint
  std::map<std::string, JointGeometry> geometry;  // per joint
  TemperatureProfile temperature;
  SensorErrors errors;
  double clock_offset_ms_sigma = 0.0;
  double jitter_ms = 0.0;
  double drop_probability = 0.0;
  Eigen::Vector3d earth_uT{20.0, 0.0, -45.0};
  double remount_deg = 0.0, remount_mm = 0.0;  // random skin offset at each mount
  std::vector<double> remount_times_s;         // later remounts
  std::vector<MovingDipole> dipoles;
  std::vector<FieldStep> steps;
  std::vector<IronObject> iron;
  RoomMotion room;
  // Calibration recordings written beside the session.
  double bias_s = 10.0, bias_temp_C = kThermalReference_C;
  double thermal_s = 600.0, thermal_from_C = 20.0, thermal_to_C = 40.0;
  double iron_s = 300.0;
};

Scenario load_scenario(const std::string& path, const Rig& rig);
Scenario parse_scenario(const YAML::Node& root, const std::string& name, const Rig& rig);

}  // namespace magdot::sim
