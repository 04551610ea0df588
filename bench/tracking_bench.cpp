// Tracking speed (issue 4, then issue 16): a warm-started localisation, a
// warm joint solve, replay throughput on one core, and replay's speed-up on
// two (targets in scripts/bench.sh).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>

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
  us.reserve(1 << 20);
  size_t i = 1;
  long steps = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto e = loc.solve(frames[i]);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    benchmark::DoNotOptimize(e);
    steps += e ? e->iterations : 0;
    i = i + 1 < frames.size() ? i + 1 : 1;
  }
  std::nth_element(us.begin(), us.begin() + us.size() / 2, us.end());
  state.counters["per_frame_median_us"] = us[us.size() / 2];
  state.counters["steps_per_frame"] = static_cast<double>(steps) / static_cast<double>(us.size());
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
  magdot::tracking::LocalizerOptions o;
  // 0: the free solve; 1, 2: the constrained solve (--model joint) of the
  // elbow's hinge (about z of S1 through the pose's translation), on the
  // fixed-size Levenberg–Marquardt (1) and on Ceres (2).
  o.frame_solver = state.range(0) == 2 ? magdot::tracking::FrameSolver::kCeres : magdot::tracking::FrameSolver::kFixedSize;
  magdot::tracking::JointTracker tracker(rig, j, magdot::tracking::Method::kJoint, o);
  if (state.range(0) > 0) {
    magdot::JointKinematics k;
    k.axis_s1 = Eigen::Vector3d::UnitZ();
    k.zero_R = magdot::rot_z(180.0);
    k.centre_s1_mm = rel.t;
    tracker.set_kinematics(k);
  }
  tracker.update(p, d);  // the global start, outside the timing
  for (auto _ : state) benchmark::DoNotOptimize(tracker.update(p, d));
}
BENCHMARK(BM_JointSolveWarm)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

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

// The body walk's first minute at 100 Hz (120,020 unit frames, ten joints),
// replayed on 1 and on 2 threads (`magdot replay --threads`): the speed-up
// is the ratio of the two rates.
void BM_ReplayBodyWalk(benchmark::State& state) {
  static const Prepared p = [] {
    std::ifstream in(kRoot + "/config/scenarios/body_walk.yaml");
    std::stringstream text;
    text << in.rdbuf();
    std::string yaml = text.str();
    for (const auto& [from, to] : {std::pair<std::string, std::string>{"duration_s: 600", "duration_s: 60"},
                                   {"cycles: 540", "cycles: 54"}})
      for (size_t at = yaml.find(from); at != std::string::npos; at = yaml.find(from, at + to.size()))
        yaml.replace(at, from.size(), to);
    const auto dir = std::filesystem::temp_directory_path() / "magdot_bench_body_walk_60s";
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "scenario.yaml") << yaml;
    Prepared q{magdot::load_rig(kRoot + "/config/rigs/body.yaml"), dir.string(), {}};
    magdot::sim::simulate_to_directory(q.rig, magdot::sim::load_scenario((dir / "scenario.yaml").string(), q.rig),
                                       q.dir);
    q.cal.source = "bench";
    magdot::calibration::fit_bias(q.rig, q.dir + "/bias.csv", q.cal);
    return q;
  }();
  long frames = 0;
  for (auto _ : state) {
    magdot::pipeline::Pipeline pipeline(p.rig, &p.cal, magdot::tracking::Method::kJoint, {});
    pipeline.set_threads(static_cast<size_t>(state.range(0)));
    frames += pipeline.replay(p.dir + "/session.csv", "/dev/null", {}).frames;
  }
  state.counters["unit_frames_per_s"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ReplayBodyWalk)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
