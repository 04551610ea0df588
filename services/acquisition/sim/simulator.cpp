#include "acquisition/sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "common/csv.h"
#include "common/error.h"
#include "common/joint_angles.h"
#include "common/physics/cylinder_field.h"
#include "common/physics/dipole_field.h"

namespace magdot::sim {
namespace {

// Beyond 15 diameters the dipole is within 0.06 % of the cylinder (octupole term).
constexpr double kCylinderRangeDiameters = 15.0;
// Calibration recordings are slow processes: sampled at no more than this.
constexpr double kCalibrationRateHz = 16.0;

struct MagnetState {
  Eigen::Vector3d position;  // world, mm
  Eigen::Vector3d moment;    // world, A·m²
};

}  // namespace

Simulator::Simulator(const Rig& rig, const Scenario& sc)
    : rig_(rig), sc_(sc), body_(build_body(rig, sc.geometry)), rng_(sc.seed) {
  for (const auto& u : rig.units) {
    UnitState s;
    s.unit = &u;
    s.magnet = u.magnet;
    if (sc.magnet_moment_pct > 0 || sc.magnet_direction_deg > 0 || sc.magnet_position_mm > 0) {
      // One draw after the other (see remount): the same session whatever compiled it.
      double d[6];
      for (double& v : d) v = normal_(rng_);
      s.magnet.moment_Am2 *= 1.0 + 0.01 * sc.magnet_moment_pct * d[0];
      const Eigen::Vector3d m = u.magnet.moment_dir;
      const Eigen::Vector3d across1 = m.unitOrthogonal(), across2 = m.cross(across1);
      s.magnet.moment_dir =
          (rot_vec(deg2rad(sc.magnet_direction_deg) * (d[1] * across1 + d[2] * across2)) * m).normalized();
      s.magnet.position_mm += sc.magnet_position_mm * Eigen::Vector3d(d[3], d[4], d[5]);
    }
    const Magnet& mag = s.magnet;
    for (const auto& p : u.sensors_mm) s.own_field.push_back(magnet_field(mag, mag.position_mm, mag.moment(), p));
    // The clock offset is kept well inside half a period so frames stay in order.
    const double limit = 0.2 / sc.rate_hz;
    s.clock_offset_s = std::clamp(normal_(rng_) * sc.clock_offset_ms_sigma * 1e-3, -limit, limit);
    units_.push_back(s);
    std::vector<SensorErrorState> errs(u.sensors_mm.size());
    if (sc.noise) {
      const SensorErrors& e = sc.errors;
      for (auto& es : errs) {
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c)
            es.gain(r, c) = (r == c ? 1.0 + e.gain_sigma * normal_(rng_) : e.cross_sigma * normal_(rng_));
        for (int a = 0; a < 3; ++a) {
          es.offset_uT[a] = e.offset_sigma_uT * normal_(rng_);
          es.k_per_C[a] = e.k_mean_per_C + e.k_sigma_per_C * normal_(rng_);
        }
      }
    }
    errors_[u.id] = errs;
  }
}

Eigen::Vector3d Simulator::magnet_field(const Magnet& shape, const Eigen::Vector3d& centre,
                                        const Eigen::Vector3d& moment, const Eigen::Vector3d& sensor) const {
  if (sc_.cylinder_magnets && (sensor - centre).norm() < kCylinderRangeDiameters * shape.diameter_mm)
    return physics::cylinder_field_uT({shape.diameter_mm, shape.length_mm}, centre, moment, sensor);
  return physics::DipoleField::field(centre, moment, sensor);
}

long Simulator::frames_per_unit() const {
  return static_cast<long>(std::floor(sc_.duration_s * sc_.rate_hz + 1e-9)) + 1;
}

void Simulator::read_unit(const UnitState& u, const std::vector<Eigen::Vector3d>& external,
                          double temp_C, UnitFrame& frame) {
  const auto& errs = errors_.at(u.unit->id);
  for (size_t i = 0; i < external.size(); ++i) {
    SensorReading r;
    r.sensor = static_cast<int>(i);
    const Eigen::Vector3d b = u.own_field[i] + external[i];
    if (!sc_.noise) {
      for (int a = 0; a < 3; ++a) r.b_uT[a] = std::clamp(b[a], -model_.full_scale_uT(a), model_.full_scale_uT(a));
      r.temp_C = temp_C;
    } else {
      const SensorErrorState& e = errs[i];
      // SPEC §1: B_corr = B_raw (1 + k (T − T_ref)), so the raw reading is the
      // corrected one divided by that factor.
      Eigen::Vector3d raw = e.gain * b + e.offset_uT;
      for (int a = 0; a < 3; ++a) raw[a] /= 1.0 + e.k_per_C[a] * (temp_C - model_.t_ref_C);
      const double sigma = model_.sigma_uT(raw.norm());
      for (int a = 0; a < 3; ++a) {
        double v = raw[a] + sigma * normal_(rng_);
        v = std::round(v / model_.resolution_uT[a]) * model_.resolution_uT[a];
        r.b_uT[a] = std::clamp(v, -model_.full_scale_uT(a), model_.full_scale_uT(a));
      }
      r.temp_C = std::round((temp_C + sc_.errors.temp_noise_C * normal_(rng_)) * 100.0) / 100.0;
    }
    frame.readings.push_back(r);
  }
}

void Simulator::run_session(SimulationSink& sink) {
  const double period = 1.0 / sc_.rate_hz;
  const long n = frames_per_unit();
  const double jitter_limit = 0.25 * period;
  // Skin remount offsets of each distal unit, redrawn at every remount.
  std::map<std::string, Pose> skin;
  size_t next_remount = 0;
  auto remount = [&] {
    for (const auto& j : rig_.joints) {
      // One draw after the other, z first: the order of a constructor's
      // arguments is the compiler's to choose (gcc drew these z, y, x), and a
      // seed must give the same session whatever compiled it.
      Eigen::Vector3d w, d;
      for (Eigen::Vector3d* v : {&w, &d})
        for (int a = 2; a >= 0; --a) (*v)[a] = normal_(rng_);
      skin[j.distal] = {rot_vec(w * deg2rad(sc_.remount_deg)), d * sc_.remount_mm};
    }
  };
  if (sc_.remount_deg > 0 || sc_.remount_mm > 0) remount();
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::map<std::string, Angles> states;
  std::vector<MagnetState> magnets(units_.size());
  std::vector<Pose> poses(units_.size());
  std::vector<Eigen::Vector3d> external;
  std::vector<UnitFrame> frames(units_.size());
  std::vector<bool> dropped(units_.size());
  std::vector<size_t> order(units_.size());
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < units_.size(); ++i) index[units_[i].unit->id] = i;

  for (long k = 0; k < n; ++k) {
    const double t = k * period;
    while (next_remount < sc_.remount_times_s.size() && sc_.remount_times_s[next_remount] <= t) {
      remount();
      ++next_remount;
    }
    for (const auto& [jid, m] : sc_.motions) states[jid] = m.at(t);
    const std::map<std::string, Pose> world = body_.unit_poses(rig_, sc_.room.root_pose(t), states, skin);
    for (size_t i = 0; i < units_.size(); ++i) {
      poses[i] = world.at(units_[i].unit->id);
      const Magnet& m = units_[i].magnet;
      magnets[i] = {poses[i].apply(m.position_mm), poses[i].R * m.moment()};
    }
    // Uniform fields and interferers, in the world frame.
    Eigen::Vector3d uniform_world = sc_.earth_uT;
    for (const auto& s : sc_.steps)
      if (t >= s.t_s) uniform_world += s.delta_uT;
    std::vector<MagnetState> extra;
    for (const auto& d : sc_.dipoles)
      if (d.present(t)) extra.push_back({d.position(t), d.moment_Am2});
    for (const auto& o : sc_.iron) {
      Eigen::Vector3d b = uniform_world;
      for (const auto& m : magnets) b += physics::DipoleField::field(m.position, m.moment, o.position_mm);
      extra.push_back({o.position_mm, o.alpha_Am2_per_uT * b});
    }
    const double temp = sc_.temperature.at(t);
    for (size_t i = 0; i < units_.size(); ++i) {
      const UnitState& u = units_[i];
      const Pose& P = poses[i];
      external.assign(u.unit->sensors_mm.size(), Eigen::Vector3d::Zero());
      for (size_t s = 0; s < external.size(); ++s) {
        const Eigen::Vector3d p = P.apply(u.unit->sensors_mm[s]);
        Eigen::Vector3d b = uniform_world;
        for (size_t j = 0; j < magnets.size(); ++j)
          if (j != i) b += magnet_field(units_[j].magnet, magnets[j].position, magnets[j].moment, p);
        for (const auto& m : extra) b += physics::DipoleField::field(m.position, m.moment, p);
        external[s] = P.R.transpose() * b;
      }
      UnitFrame& f = frames[i];
      f.unit = u.unit->id;
      f.readings.clear();
      const double jitter = std::clamp(normal_(rng_) * sc_.jitter_ms * 1e-3, -jitter_limit, jitter_limit);
      f.t_s = std::max(0.0, t + u.clock_offset_s + jitter);
      read_unit(u, external, temp, f);
      dropped[i] = sc_.drop_probability > 0 && uniform(rng_) < sc_.drop_probability;
      order[i] = i;
    }
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return frames[a].t_s < frames[b].t_s; });
    for (size_t i : order)
      if (!dropped[i]) sink.frame(frames[i]);
    for (const auto& j : rig_.joints) {
      const size_t p = index.at(j.proximal), d = index.at(j.distal);
      const Pose bone = sc_.geometry.at(j.id).relative_pose(states.at(j.id));
      if (!dropped[p]) {
        const Angles a = joint_angles(j, bone.R);
        sink.angles({frames[p].t_s, j.id, j.dof, a.theta_deg, a.phi_deg});
        sink.relative({frames[p].t_s, j.id, poses[p].inverse() * poses[d], states.at(j.id),
                       poses[p].R.transpose() * uniform_world});
      }
      for (auto [obs, tgt] : {std::pair{p, d}, std::pair{d, p}}) {
        if (dropped[obs]) continue;
        const Pose inv = poses[obs].inverse();
        sink.pose({frames[obs].t_s, units_[obs].unit->id, units_[tgt].unit->id,
                   inv.apply(magnets[tgt].position), (inv.R * magnets[tgt].moment).normalized()});
      }
    }
  }
}

void Simulator::run_alone(SimulationSink& sink, double duration_s,
                          const std::function<double(double)>& temperature,
                          const std::function<Eigen::Matrix3d(double)>& orientation) {
  const double rate = std::min(sc_.rate_hz, kCalibrationRateHz);
  const long n = static_cast<long>(std::floor(duration_s * rate + 1e-9)) + 1;
  std::vector<Eigen::Vector3d> external;
  UnitFrame f;
  for (long k = 0; k < n; ++k) {
    const double t = k / rate;
    for (const auto& u : units_) {
      // Each unit alone, far from the others: its own magnet and the Earth field.
      external.assign(u.unit->sensors_mm.size(), orientation(t).transpose() * sc_.earth_uT);
      f.unit = u.unit->id;
      f.t_s = t;
      f.readings.clear();
      read_unit(u, external, temperature(t), f);
      sink.frame(f);
    }
  }
}

void Simulator::run_bias(SimulationSink& sink) {
  run_alone(sink, sc_.bias_s, [this](double) { return sc_.bias_temp_C; }, [](double) -> Eigen::Matrix3d { return Eigen::Matrix3d::Identity(); });
}

void Simulator::run_thermal(SimulationSink& sink) {
  run_alone(
      sink, sc_.thermal_s,
      [this](double t) { return sc_.thermal_from_C + (sc_.thermal_to_C - sc_.thermal_from_C) * t / sc_.thermal_s; },
      [](double) -> Eigen::Matrix3d { return Eigen::Matrix3d::Identity(); });
}

void Simulator::run_iron(SimulationSink& sink) {
  // Three incommensurate turning rates sweep the unit's attitude over the sphere.
  run_alone(sink, sc_.iron_s, [this](double) { return sc_.bias_temp_C; },
            [](double t) -> Eigen::Matrix3d { return rot_z(23.0 * t) * rot_x(37.0 * t) * rot_y(11.0 * t); });
}

namespace {

class DirectorySink : public SimulationSink {
 public:
  DirectorySink(const std::string& dir, long total, const std::function<void(double)>& progress)
      : session_(dir + "/session.csv"),
        truth_(dir + "/truth.csv", {"t_s", "joint", "theta_deg", "phi_deg"}),
        poses_(dir + "/poses_truth.csv", {"t_s", "observer", "target", "x_mm", "y_mm", "z_mm", "mx", "my", "mz"}),
        total_(total),
        progress_(progress) {}
  void frame(const UnitFrame& f) override {
    session_.write(f);
    if (progress_ && (++frames_ % 4096 == 0)) progress_(std::min(1.0, double(frames_) / total_));
  }
  void angles(const TruthAngles& a) override {
    truth_.num(a.t_s, 6).str(a.joint).num(a.theta_deg, 9);
    if (a.dof == 2) truth_.num(a.phi_deg, 9); else truth_.blank();
    truth_.end_row();
  }
  void pose(const TruthPose& p) override {
    poses_.num(p.t_s, 6).str(p.observer).str(p.target);
    for (int i = 0; i < 3; ++i) poses_.num(p.position_mm[i], 9);
    for (int i = 0; i < 3; ++i) poses_.num(p.moment_dir[i], 9);
    poses_.end_row();
  }
  void close() {
    session_.close();
    truth_.close();
    poses_.close();
  }

 private:
  RawRecordingWriter session_;
  CsvWriter truth_, poses_;
  long total_, frames_ = 0;
  std::function<void(double)> progress_;
};

class RecordingSink : public SimulationSink {
 public:
  explicit RecordingSink(const std::string& path) : w_(path) {}
  void frame(const UnitFrame& f) override { w_.write(f); }
  void close() { w_.close(); }

 private:
  RawRecordingWriter w_;
};

}  // namespace

void simulate_to_directory(const Rig& rig, const Scenario& scenario, const std::string& dir,
                           const std::function<void(double)>& progress) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) fail(dir, 0, "", "cannot create output directory: " + ec.message());
  Simulator sim(rig, scenario);
  {
    DirectorySink sink(dir, sim.frames_per_unit() * static_cast<long>(rig.units.size()), progress);
    sim.run_session(sink);
    sink.close();
  }
  {
    RecordingSink bias(dir + "/bias.csv");
    sim.run_bias(bias);
    bias.close();
  }
  {
    RecordingSink thermal(dir + "/thermal.csv");
    sim.run_thermal(thermal);
    thermal.close();
  }
  {
    RecordingSink iron(dir + "/iron.csv");
    sim.run_iron(iron);
    iron.close();
  }
  {
    // The magnets as simulated (within the scenario's tolerances of the rig's).
    CsvWriter m(dir + "/magnets_truth.csv", {"unit", "moment_Am2", "mx", "my", "mz", "x_mm", "y_mm", "z_mm"});
    const std::vector<Magnet> magnets = sim.magnets();
    for (size_t i = 0; i < magnets.size(); ++i) {
      const Magnet& g = magnets[i];
      m.str(rig.units[i].id).num(g.moment_Am2, 9);
      for (int k = 0; k < 3; ++k) m.num(g.moment_dir[k], 9);
      for (int k = 0; k < 3; ++k) m.num(g.position_mm[k], 6);
      m.end_row();
    }
    m.close();
  }
  if (progress) progress(1.0);
}

}  // namespace magdot::sim
