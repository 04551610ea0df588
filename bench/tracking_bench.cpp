// Issue 4 speed: a warm-started localisation (target: at most 30 µs median)
// and replay throughput (target: at least 20,000 unit frames per second).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "acquisition/sim/simulator.h"
#include "calibration/bias_fit.h"
#include "calibration/frame_corrector.h"
#include "calibration/thermal_fit.h"
#include "pipeline/pipeline.h"
#include "common/physics/dipole_field.h"
#include "common/recording.h"
#include "tracking/joint_tracker.h"
#include "tracking/localizer.h"

namespace {

const std::string kRoot = MAGDOT_SOURCE_DIR;

// A shipped scenario simulated into a scratch directory and calibrated
// (thermal when asked, then bias), as a user would before replaying.
struct Prepared {
  magdot::Rig rig;
  std::string dir;
  magdot::calibration::Calibration cal;
};
Prepared prepare(const std::string& rig_name, const std::string& scenario, bool thermal) {
  Prepared p{magdot::load_rig(kRoot + "/config/rigs/" + rig_name + ".yaml"),
             (std::filesystem::temp_directory_path() / ("magdot_bench_" + scenario)).string(), {}};
  const auto sc = magdot::sim::load_scenario(kRoot + "/config/scenarios/" + scenario + ".yaml", p.rig);
  magdot::sim::simulate_to_directory(p.rig, sc, p.dir);
  p.cal.source = "bench";
  if (thermal) magdot::calibration::fit_thermal(p.rig, p.dir + "/thermal.csv", p.cal);
  magdot::calibration::fit_bias(p.rig, p.dir + "/bias.csv", p.cal);
  return p;
}

// Frame after frame of the elbow sweep as the proximal unit sees it,
// calibrated and weighted: each solve starts from the previous frame's pose.
void BM_WarmStartedLocalisation(benchmark::State& state) {
  const auto [rig, dir, cal] = prepare("elbow", "elbow_sweep", false);
  const magdot::calibration::FrameCorrector correct(rig, &cal);
  std::vector<std::vector<magdot::tracking::WeightedReading>> frames;
  magdot::RawRecordingReader reader(dir + "/session.csv", &rig);
  magdot::UnitFrame f;
  while (reader.next(f)) {
    if (f.unit != "elbow_p") continue;
    correct.apply(f);
    frames.push_back(magdot::tracking::weigh_readings(rig.units[0], f));
  }
  std::filesystem::remove_all(dir);
  magdot::tracking::LocalizerOptions options;
  // 0: the default (paper's dipole), 1: with the octupole
  options.field = state.range(0) == 1 ? magdot::tracking::FieldModel::kOctupole : magdot::tracking::FieldModel::kDipole;
  magdot::tracking::MagnetLocalizer loc(rig.units[1].magnet, options);
  loc.solve(frames[0]);  // the global start, outside the timing
  // The figure is the median over frames: time each solve.
  std::vector<double> us;
  size_t i = 1;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(loc.solve(frames[i]));
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    i = i + 1 < frames.size() ? i + 1 : 1;
  }
  std::nth_element(us.begin(), us.begin() + us.size() / 2, us.end());
  state.counters["per_frame_median_us"] = us[us.size() / 2];
}
// Five repetitions: this machine's timing noise is large; their median is quoted.
BENCHMARK(BM_WarmStartedLocalisation)->Arg(1)->Arg(0)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

// One warm-started frame pair of the default joint solver.
void BM_JointSolveWarm(benchmark::State& state) {
  const magdot::Rig rig = magdot::load_rig(kRoot + "/config/rigs/elbow.yaml");
  const magdot::Joint& j = rig.joints[0];
  const magdot::Unit& u1 = rig.units[0];
  const magdot::Unit& u2 = rig.units[1];
  const magdot::SensorModel model;
  const magdot::Pose rel{magdot::rot_z(210.0), Eigen::Vector3d(-20, 45, 1)};
  auto readings = [&](const magdot::Unit& obs, const magdot::Unit& tgt, const magdot::Pose& tgt_in_obs) {
    std::vector<magdot::tracking::WeightedReading> r;
    for (const auto& s : obs.sensors_mm) {
      const Eigen::Vector3d b = magdot::physics::DipoleField::field(
          tgt_in_obs.apply(tgt.magnet.position_mm), tgt_in_obs.R * tgt.magnet.moment(), s);
      r.push_back({s, b, Eigen::Vector3d::Constant(1.0 / model.sigma_uT(b.norm() + 700))});
    }
    return r;
  };
  const auto p = readings(u1, u2, rel), d = readings(u2, u1, rel.inverse());
  magdot::tracking::JointTracker tracker(rig, j, magdot::tracking::Method::kJoint);
  tracker.update(p, d);  // the global start, outside the timing
  for (auto _ : state) benchmark::DoNotOptimize(tracker.update(p, d));
}
BENCHMARK(BM_JointSolveWarm)->Unit(benchmark::kMicrosecond);

// The knee through three minutes of gait at 100 Hz (36,000 unit frames): a
// session long enough that the first frame's global start does not count.
void BM_ReplayKneeGait(benchmark::State& state) {
  const auto [rig, dir, cal] = prepare("knee", "knee_gait", true);
  long frames = 0;
  for (auto _ : state) {
    magdot::pipeline::Pipeline p(rig, &cal, magdot::tracking::Method::kJoint, {});
    frames += p.replay(dir + "/session.csv", "/dev/null", {}).frames;
  }
  state.counters["unit_frames_per_s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_ReplayKneeGait)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
