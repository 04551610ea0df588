#pragma once
// The MagDot simulator: the fields of every magnet at every sensor of every
// unit (exact cylinder near, point dipole far), the Earth field turning with
// the body, interference, and the MLX90393 sensor model of SPEC §1 (gain and
// soft-iron errors, offsets, thermal drift, noise, quantisation, clipping),
// sampled with per-unit clock offset, jitter and dropped frames.
#include <functional>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "common/kinematics.h"
#include "acquisition/sim/scenario.h"
#include "common/recording.h"
#include "common/rig.h"
#include "common/sensor_model.h"

namespace magdot::sim {

// What the simulator knows and the tracker should find.
struct TruthAngles {
  double t_s;  // proximal unit's frame time
  std::string joint;
  int dof;
  double theta_deg, phi_deg;
};
struct TruthPose {
  double t_s;  // observer's frame time
  std::string observer, target;
  Eigen::Vector3d position_mm, moment_dir;  // target magnet in the observer frame
};

// The units' true relative pose (S2 in S1, skin included) at the proximal
// unit's frame time: what the readings encode, for the Cramér-Rao bound.
struct TruthRelative {
  double t_s;
  std::string joint;
  Pose s2_in_s1;
  Angles angles;                   // the bone's angles (s2_in_s1 adds the skin's turn)
  Eigen::Vector3d uniform_s1_uT;   // the uniform field (Earth, steps) in the proximal unit
};

class SimulationSink {
 public:
  virtual ~SimulationSink() = default;
  virtual void frame(const UnitFrame& f) = 0;
  virtual void angles(const TruthAngles&) {}
  virtual void pose(const TruthPose&) {}
  virtual void relative(const TruthRelative&) {}
};

// Keeps only the true relative poses (for the Cramér-Rao bound).
class RelativePoseSink : public SimulationSink {
 public:
  void frame(const UnitFrame&) override {}
  void relative(const TruthRelative& r) override { poses.push_back(r); }
  std::vector<TruthRelative> poses;
};

// Per-sensor errors drawn once per unit (the same in the session and in the
// calibration recordings, as with a real board).
struct SensorErrorState {
  Eigen::Matrix3d gain = Eigen::Matrix3d::Identity();
  Eigen::Vector3d offset_uT = Eigen::Vector3d::Zero();
  Eigen::Vector3d k_per_C = Eigen::Vector3d::Zero();
};

class Simulator {
 public:
  Simulator(const Rig& rig, const Scenario& scenario);

  // The session: every unit frame in time order, with the truth.
  void run_session(SimulationSink& sink);
  // Bias recording (Sec. 3.3.1): units stationary, 1 m apart, constant temperature.
  void run_bias(SimulationSink& sink);
  // Thermal recording (Sec. 3.4): the same while the temperature sweeps.
  void run_thermal(SimulationSink& sink);
  // Iron recording: each unit alone, turned about in the Earth field at the
  // bias temperature (for the hard- and soft-iron ellipsoid fit).
  void run_iron(SimulationSink& sink);

  long frames_per_unit() const;
  // Each unit's magnet as simulated, in the rig's order.
  std::vector<Magnet> magnets() const {
    std::vector<Magnet> m;
    for (const auto& u : units_) m.push_back(u.magnet);
    return m;
  }
  const std::vector<SensorErrorState>& errors(const std::string& unit) const { return errors_.at(unit); }
  const SensorModel& sensor_model() const { return model_; }
  // The field of a magnet of the rig of the given shape (the simulator's
  // magnet model: the exact cylinder near, the dipole far).
  Eigen::Vector3d magnet_field(const Magnet& shape, const Eigen::Vector3d& centre, const Eigen::Vector3d& moment,
                               const Eigen::Vector3d& sensor) const;

 private:
  struct UnitState {
    const Unit* unit;
    Magnet magnet;  // the real one: the rig's within the scenario's tolerances
    std::vector<Eigen::Vector3d> own_field;  // own magnet at each sensor, unit frame
    double clock_offset_s = 0.0;
  };
  // Reads one unit at temperature `temp_C` given the external field per
  // sensor (unit frame), appending to `frame`.
  void read_unit(const UnitState& u, const std::vector<Eigen::Vector3d>& external, double temp_C,
                 UnitFrame& frame);
  void run_alone(SimulationSink& sink, double duration_s, const std::function<double(double)>& temperature,
                 const std::function<Eigen::Matrix3d(double)>& orientation);

  const Rig& rig_;
  const Scenario& sc_;
  SensorModel model_;
  Body body_;
  std::vector<UnitState> units_;
  std::map<std::string, std::vector<SensorErrorState>> errors_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

// Writes session.csv, truth.csv, poses_truth.csv, bias.csv and thermal.csv
// (SPEC §4), and iron.csv, into `dir`. `progress` (may be empty) is called with 0..1.
void simulate_to_directory(const Rig& rig, const Scenario& scenario, const std::string& dir,
                           const std::function<void(double)>& progress = {});

}  // namespace magdot::sim
