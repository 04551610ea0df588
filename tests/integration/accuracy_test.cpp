// Issue 4 accuracy, measured on the project's simulator: simulate, calibrate
// (thermal, then bias), replay with the default estimator, and compare with
// the truth and with the Cramér-Rao bound of the same scenario.
#include <gtest/gtest.h>

#include <cmath>

#include "acquisition/sim/simulator.h"
#include "common/calibration_file.h"
#include "calibration/iron_calibration.h"
#include "calibration/bias_fit.h"
#include "calibration/frame_corrector.h"
#include "calibration/thermal_fit.h"
#include "common/csv.h"
#include "common/results_csv.h"
#include "pipeline/pipeline.h"
#include "support/test_support.h"
#include "tracking/crlb.h"
#include "tracking/evaluation.h"
#include "tracking/motion_filter.h"

namespace magdot {
namespace {

struct Result {
  std::string dir;  // session, truth and angles.csv
  calibration::Calibration cal;
  pipeline::PipelineCounts counts;
  tracking::JointEvaluation eval;
  double crlb_theta = 0, crlb_phi = 0;  // RMS bound
};

Result run(const std::string& rig_file, const YAML::Node& scenario_doc, const std::string& name,
           tracking::Method method = tracking::Method::kJoint, bool thermal = true, bool iron = false,
           bool expect_all_solved = true) {
  const Rig rig = load_rig(test::source_path(rig_file));
  const sim::Scenario sc = sim::parse_scenario(scenario_doc, name, rig);
  const std::string dir = test::scratch_dir(name);
  sim::simulate_to_directory(rig, sc, dir);
  calibration::Calibration cal;
  cal.source = dir + "/cal.yaml";
  if (thermal) calibration::fit_thermal(rig, dir + "/thermal.csv", cal);
  calibration::fit_bias(rig, dir + "/bias.csv", cal);
  if (iron) calibration::fit_iron(rig, dir + "/iron.csv", cal);
  pipeline::Pipeline p(rig, &cal, method, {});
  Result r;
  r.dir = dir;
  r.cal = cal;
  r.counts = p.replay(dir + "/session.csv", dir + "/angles.csv", {});
  if (expect_all_solved) {
    EXPECT_EQ(r.counts.unsolved, 0);
  }
  const auto ev = tracking::evaluate(read_angles(dir + "/truth.csv"), read_angles(dir + "/angles.csv"));
  r.eval = ev.begin()->second;
  sim::RelativePoseSink sink;
  sim::Simulator(rig, sc).run_session(sink);
  const Joint& j = rig.joints[0];
  double s2t = 0, s2p = 0;
  for (const auto& rel : sink.poses) {
    const auto b = tracking::joint_angle_crlb(*rig.find_unit(j.proximal), *rig.find_unit(j.distal), j, rel.s2_in_s1, {});
    s2t += b.sigma_theta_deg * b.sigma_theta_deg;
    s2p += b.sigma_phi_deg * b.sigma_phi_deg;
  }
  r.crlb_theta = std::sqrt(s2t / sink.poses.size());
  r.crlb_phi = std::sqrt(s2p / sink.poses.size());
  std::printf("%s: rmse theta %.3f (bound %.3f), phi %.3f (bound %.3f), coverage %.1f%%\n", name.c_str(),
              r.eval.theta.rmse(), r.crlb_theta, r.eval.phi.rmse(), r.crlb_phi, 100 * r.eval.coverage());
  return r;
}

YAML::Node scenario(const std::string& file) { return load_yaml_file(test::source_path("config/scenarios/" + file)); }

// An error no honest unflagged row may carry: over five times the largest
// bound of the canonical scenarios.
constexpr double kWrongDeg = 20.0;

// Angle errors over [t0, t1) of a replay against its truth, and how many of
// those rows carry the residual flag.
struct Window {
  tracking::ErrorStats err;
  long flagged = 0;
  long saturated = 0;
  long interference = 0;
  long silent_wrong = 0;  // rows off by more than kWrongDeg with no flag
};
Window window(const Result& r, double t0, double t1, const std::string& angles = "angles.csv") {
  const auto truth = read_angles(r.dir + "/truth.csv");
  std::map<long long, double> true_theta;
  for (const auto& t : truth) true_theta[std::llround(t.t_s * 1e6)] = t.theta_deg;
  CsvReader in(r.dir + "/" + angles);
  const size_t ct = in.require("t_s"), cth = in.require("theta_deg"), cq = in.require("quality");
  Window w;
  while (in.next()) {
    const double t = in.number(ct);
    if (t < t0 || t >= t1) continue;
    w.err.add(in.number(cth) - true_theta.at(std::llround(t * 1e6)));
    const long q = in.integer(cq);
    w.flagged += (q & tracking::kQualityResidual) != 0;
    w.saturated += (q & tracking::kQualitySaturated) != 0;
    w.interference += (q & tracking::kQualityInterference) != 0;
    w.silent_wrong += q == 0 && std::abs(w.err.last) > kWrongDeg;
  }
  return w;
}

TEST(Accuracy, ElbowSweepWithinOnePointTwoFiveOfTheBound) {
  const Result r = run("config/rigs/elbow.yaml", scenario("elbow_sweep.yaml"), "acc_elbow");
  EXPECT_EQ(r.counts.unpaired, 0);
  EXPECT_DOUBLE_EQ(r.eval.coverage(), 1.0);
  EXPECT_LE(r.eval.theta.rmse(), 1.25 * r.crlb_theta);
}

TEST(Accuracy, ShoulderRandomWithinOnePointTwoFiveOfTheBound) {
  const Result r = run("config/rigs/shoulder.yaml", scenario("shoulder_random.yaml"), "acc_shoulder");
  EXPECT_DOUBLE_EQ(r.eval.coverage(), 1.0);
  EXPECT_LE(r.eval.theta.rmse(), 1.25 * r.crlb_theta);
  EXPECT_LE(r.eval.phi.rmse(), 1.25 * r.crlb_phi);
}

TEST(Accuracy, ThermalCompensationHoldsTheWarmUp) {
  YAML::Node warm = scenario("elbow_thermal.yaml");
  YAML::Node constant = scenario("elbow_thermal.yaml");
  constant["temperature"] = YAML::Load("{profile: constant, value_C: 27}");
  const Result c = run("config/rigs/elbow.yaml", constant, "acc_const");
  const Result w = run("config/rigs/elbow.yaml", warm, "acc_warm");
  const Result n = run("config/rigs/elbow.yaml", warm, "acc_warm_nothermal", tracking::Method::kJoint, false);
  EXPECT_LE(w.eval.theta.rmse(), 1.10 * c.eval.theta.rmse());
  EXPECT_GE(n.eval.theta.rmse(), 1.5 * c.eval.theta.rmse());
}

// Sensors with gain and cross-axis errors of several percent: the iron map
// recovers most of what they cost.
TEST(Accuracy, IronCalibrationCorrectsLargeGainErrors) {
  YAML::Node doc = scenario("elbow_sweep.yaml");
  doc["sensor_errors"] = YAML::Load("{gain_sigma: 0.05, cross_sigma: 0.02}");
  const Result plain = run("config/rigs/elbow.yaml", doc, "acc_gain_plain");
  const Result iron = run("config/rigs/elbow.yaml", doc, "acc_gain_iron", tracking::Method::kJoint, true, true);
  EXPECT_LT(iron.eval.theta.rmse(), 0.85 * plain.eval.theta.rmse());
  EXPECT_LE(iron.eval.theta.rmse(), 1.30 * iron.crlb_theta);
}

// Skin deformation of 10 % of the flexion and a 3° remount: calibrated from
// the zero and 90° holds, the sweep after them is as good as without skin.
TEST(Accuracy, SkinCalibrationRemovesDeformation) {
  const Result r = run("config/rigs/elbow.yaml", scenario("elbow_skin.yaml"), "acc_skin");
  const Window uncalibrated = window(r, 14, 1e9);  // the sweep after the holds
  const Rig rig = load_rig(test::source_path("config/rigs/elbow.yaml"));
  calibration::Calibration cal;
  cal.source = r.dir + "/cal.yaml";
  calibration::fit_thermal(rig, r.dir + "/thermal.csv", cal);
  calibration::fit_bias(rig, r.dir + "/bias.csv", cal);
  cal.joints["elbow"] = pipeline::fit_skin(rig, cal, r.dir + "/session.csv", "elbow", {1, 5, 9, 13, 90}).skin;
  pipeline::Pipeline(rig, &cal, tracking::Method::kJoint, {}).replay(r.dir + "/session.csv", r.dir + "/angles.csv", {});
  const Window calibrated = window(r, 14, 1e9);

  YAML::Node clean = scenario("elbow_skin.yaml");
  clean["kinematics"]["elbow"]["skin_slope"] = 0.0;
  clean["skin"]["remount_deg"] = 0.0;
  clean["skin"]["remount_mm"] = 0.0;
  const Window no_skin = window(run("config/rigs/elbow.yaml", clean, "acc_noskin"), 14, 1e9);
  std::printf("sweep after the holds: uncalibrated %.3f, skin-calibrated %.3f, no skin at all %.3f\n",
              uncalibrated.err.rmse(), calibrated.err.rmse(), no_skin.err.rmse());
  EXPECT_GT(uncalibrated.err.rmse(), 2.0 * no_skin.err.rmse());
  EXPECT_LE(calibrated.err.rmse(), 1.15 * no_skin.err.rmse());
}

TEST(Accuracy, KneeGaitWalkJogRunWithinOnePointTwoFiveOfTheBound) {
  const Result r = run("config/rigs/knee.yaml", scenario("knee_gait.yaml"), "acc_knee");
  EXPECT_DOUBLE_EQ(r.eval.coverage(), 1.0);
  EXPECT_LE(r.eval.theta.rmse(), 1.25 * r.crlb_theta);
  // Each style on its own (one minute each) stays as good.
  for (int style = 0; style < 3; ++style) {
    const Window w = window(r, 60.0 * style, 60.0 * (style + 1));
    EXPECT_GT(w.err.n, 5000);
    EXPECT_LE(w.err.rmse(), 1.25 * 1.2 * r.crlb_theta) << "style " << style;
  }
}

// A phone (5e-3 A·m²) comes to 6 cm over 8–24 s, stays until 32 s and leaves
// by 40 s; a uniform step at 44 s; an iron object throughout. Its field is
// nearly uniform over each unit and is taken up by the background terms, so
// the errors stay as they are; but the two units then see different uniform
// fields, which the interference flag marks (this needs the iron step, whose
// hard-iron centres give each unit's background reference).
TEST(Accuracy, PhoneAtSixCentimetresIsFlaggedAndErrorsStayBounded) {
  const Result r = run("config/rigs/elbow.yaml", scenario("elbow_interference.yaml"), "acc_interference",
                       tracking::Method::kJoint, true, true);
  const Window near = window(r, 24, 32), clear = window(r, 0, 16), after = window(r, 40, 64);
  const long clear_n = clear.err.n + after.err.n, clear_flagged = clear.interference + after.interference;
  std::printf("phone at 6 cm: rmse %.3f, %ld/%ld flagged; clear: rmse %.3f, %ld/%ld flagged\n", near.err.rmse(),
              near.interference, near.err.n, after.err.rmse(), clear_flagged, clear_n);
  EXPECT_GE(near.interference, near.err.n * 9 / 10);
  EXPECT_LE(clear_flagged, clear_n / 100);
  EXPECT_LE(near.err.rmse(), 1.25 * r.crlb_theta);
  EXPECT_LE(after.err.rmse(), 1.25 * r.crlb_theta);
  EXPECT_EQ(near.silent_wrong + clear.silent_wrong + after.silent_wrong, 0);
}

// A magnet four times the phone (2e-2 A·m², a magnetic clasp or a strong
// speaker) on the same path: its gradient no longer fits the model, and the
// residual flag marks the frames while it is close; the angles stay bounded.
TEST(Accuracy, StrongerInterfererIsFlaggedWhileClose) {
  YAML::Node doc = scenario("elbow_interference.yaml");
  doc["interference"][0]["dipole"]["moment_Am2"] = YAML::Load("[0, 1.2e-2, 1.6e-2]");
  const Result r = run("config/rigs/elbow.yaml", doc, "acc_interference_strong");
  const Window near = window(r, 24, 32), far = window(r, 0, 16), after = window(r, 44, 64);
  std::printf("2e-2 A·m² at 6 cm: rmse %.3f, %ld/%ld flagged; far: %ld/%ld flagged\n", near.err.rmse(), near.flagged,
              near.err.n, far.flagged + after.flagged, far.err.n + after.err.n);
  EXPECT_GE(near.flagged, near.err.n / 4);
  EXPECT_LE(far.flagged + after.flagged, 2);
  EXPECT_LE(near.err.rmse(), 1.5 * r.crlb_theta);
  EXPECT_EQ(near.silent_wrong, 0);
}

// The hip placed for walking (config/rigs/hip_placed.yaml): the free solve of
// its first frame from the two localisations falls into a mirror of the true
// pose (θ 37°, φ 158° for 75°, −5°: χ²/dof beyond the lost threshold, the
// row flagged); the start turned half a turn about the units' axes finds the
// true one, and no row is off.
TEST(Accuracy, AHipsStartInAMirroredPoseIsEscaped) {
  const Result r = run("config/rigs/hip_placed.yaml", scenario("hip_walk.yaml"), "hip_walk", tracking::Method::kJoint,
                       true, true);
  EXPECT_EQ(r.eval.matched, r.eval.truth_rows);
  EXPECT_LT(r.eval.theta.max_abs, kWrongDeg);
  EXPECT_LT(r.eval.phi.max_abs, kWrongDeg);
  EXPECT_LT(r.eval.theta.rmse(), 2.5);
  EXPECT_LT(r.eval.phi.rmse(), 2.5);
}

// The whole body walking: ten joints, each unit also seeing the magnets of
// the neighbouring joints, which the tracker does not model.
TEST(Accuracy, BodyWalkEveryJointNearItsBound) {
  const Rig rig = load_rig(test::source_path("config/rigs/body.yaml"));
  YAML::Node doc = scenario("body_walk.yaml");
  doc["duration_s"] = 10;
  doc["calibration"] = YAML::Load("{bias_temp_C: 31, thermal_s: 300, iron_s: 30}");
  const sim::Scenario sc = sim::parse_scenario(doc, "body_walk", rig);
  const std::string dir = test::scratch_dir("acc_body");
  sim::simulate_to_directory(rig, sc, dir);
  calibration::Calibration cal;
  cal.source = dir + "/cal.yaml";
  calibration::fit_thermal(rig, dir + "/thermal.csv", cal);
  calibration::fit_bias(rig, dir + "/bias.csv", cal);
  const auto counts = pipeline::Pipeline(rig, &cal, tracking::Method::kJoint, {}).replay(dir + "/session.csv", dir + "/a.csv", {});
  EXPECT_EQ(counts.unpaired + counts.unsolved, 0);
  const auto ev = tracking::evaluate(read_angles(dir + "/truth.csv"), read_angles(dir + "/a.csv"));
  sim::RelativePoseSink sink;
  sim::Simulator(rig, sc).run_session(sink);
  std::map<std::string, std::pair<double, double>> bound2;
  std::map<std::string, long> n;
  for (const auto& rel : sink.poses) {
    const Joint& j = *rig.find_joint(rel.joint);
    const auto b = tracking::joint_angle_crlb(*rig.find_unit(j.proximal), *rig.find_unit(j.distal), j, rel.s2_in_s1, {});
    bound2[j.id].first += b.sigma_theta_deg * b.sigma_theta_deg;
    bound2[j.id].second += b.sigma_phi_deg * b.sigma_phi_deg;
    ++n[j.id];
  }
  ASSERT_EQ(ev.size(), 10u);
  for (const auto& [id, e] : ev) {
    const double bt = std::sqrt(bound2[id].first / n[id]), bp = std::sqrt(bound2[id].second / n[id]);
    std::printf("%-10s theta %.3f (bound %.3f)  phi %.3f (bound %.3f)\n", id.c_str(), e.theta.rmse(), bt,
                e.phi.rmse(), bp);
    EXPECT_DOUBLE_EQ(e.coverage(), 1.0) << id;
    EXPECT_LE(e.theta.rmse(), 1.5 * bt) << id;
    if (e.has_phi) {
      EXPECT_LE(e.phi.rmse(), 1.5 * bp) << id;
    }
  }
}

// A strong uniform field (10–20 s) drives the z axes of most sensors to full
// scale: those frames are flagged saturated, and (the uncalibrated gain
// errors turn 8.6 mT into gradients) flagged as not fitting the model; a
// field that clips everything (30–35 s) gives no rows, counted as unsolved.
TEST(Accuracy, ClippedSensorsAreFlaggedNotGuessed) {
  YAML::Node doc = scenario("elbow_sweep.yaml");
  doc["interference"] = YAML::Load(
      "[{field_step: {t_s: 10, delta_uT: [0, 0, 8600]}}, {field_step: {t_s: 20, delta_uT: [0, 0, -8600]}},"
      " {field_step: {t_s: 30, delta_uT: [9000, 9000, 9000]}}, {field_step: {t_s: 35, delta_uT: [-9000, -9000, -9000]}}]");
  const Result r = run("config/rigs/elbow.yaml", doc, "acc_clip", tracking::Method::kJoint, true, false, false);
  const Window clipped = window(r, 10.5, 20), clear = window(r, 0, 10), gone = window(r, 30.1, 35);
  std::printf("partly clipped: %ld/%ld flagged saturated, %ld residual, rmse %.3f; clear: %ld flagged\n",
              clipped.saturated, clipped.err.n, clipped.flagged, clipped.err.rmse(), clear.saturated);
  EXPECT_EQ(clipped.saturated, clipped.err.n);
  EXPECT_GT(clipped.err.n, 140);
  EXPECT_EQ(clear.saturated, 0);
  EXPECT_EQ(clipped.silent_wrong, 0);
  EXPECT_EQ(clear.silent_wrong, 0);
  EXPECT_EQ(gone.err.n, 0);
  EXPECT_GE(r.counts.unsolved, 75);
}

// Dropped frames give no row for their joint, never a guess, and are counted.
TEST(Accuracy, DroppedFramesGiveNoRowsAndAreCounted) {
  YAML::Node doc = scenario("elbow_sweep.yaml");
  doc["drop_probability"] = 0.05;
  doc["clock"] = YAML::Load("{offset_ms_sigma: 3, jitter_ms: 2}");
  const Result r = run("config/rigs/elbow.yaml", doc, "acc_drops");
  EXPECT_GT(r.counts.unpaired, 10);
  EXPECT_LT(r.eval.coverage(), 0.97);
  EXPECT_GT(r.eval.coverage(), 0.85);
  EXPECT_EQ(r.eval.matched, r.counts.pairs - r.counts.unsolved);  // every row is a truth frame
  EXPECT_LE(r.eval.theta.rmse(), 1.25 * r.crlb_theta);
}

// Errors pooled over runs: the RMSE over all their rows.
void pool(tracking::ErrorStats& into, const tracking::ErrorStats& e) {
  into.n += e.n;
  into.sum += e.sum;
  into.sum2 += e.sum2;
}

// Mean and standard error of the mean of per-run figures.
std::pair<double, double> mean_and_error(const std::vector<double>& x) {
  double s = 0, s2 = 0;
  for (const double v : x) s += v, s2 += v * v;
  const double n = static_cast<double>(x.size()), m = s / n;
  return {m, std::sqrt(std::max(0.0, (s2 / n - m * m) / (n - 1)))};
}

// Four hours at 2 Hz with the body warming up: the last five minutes are as
// good as the first five (no drift), to the issue's 5 %. One run cannot show
// that: the ratio of its two windows' RMSE spreads by 4 % (free estimator)
// to 14 % (smoother, whose errors are correlated over many rows). So the
// windows are pooled over kDriftRuns independent runs (seeds), and the test
// checks that this resolves 5 % (the per-run ratios' standard error at most
// half of it) before it holds the pooled ratio to it.
constexpr int kDriftRuns = 48;

TEST(Accuracy, FourHourRunsDoNotDrift) {
  const Rig rig = load_rig(test::source_path("config/rigs/elbow.yaml"));
  // Each run starts with the issue's 15 s calibration motion (one sweep
  // through the elbow's range), then moves at random. Free estimator: the
  // five minutes after the calibration motion and the last five. The joint
  // model, calibrated from the first ten minutes, and both filters: 10-15
  // minutes against the last five (neither the constrained solve nor the
  // filter drifts).
  struct Windows {
    tracking::ErrorStats first, last;
    std::vector<double> ratio, shift;  // per run: RMSE last/first, mean last - first
    void add(const Window& f, const Window& l) {
      pool(first, f.err);
      pool(last, l.err);
      ratio.push_back(l.err.rmse() / f.err.rmse());
      shift.push_back(l.err.mean() - f.err.mean());
    }
  };
  std::map<std::string, Windows> by_estimator;
  for (int k = 0; k < kDriftRuns; ++k) {
    YAML::Node doc = YAML::Load(R"(rate_hz: 2
motions:
  elbow:
    - sweep: {from_deg: 0, to_deg: 120, period_s: 15}
    - random: {duration_s: 14385, theta_min_deg: 0, theta_max_deg: 120, max_hz: 0.05}
temperature: {profile: warmup, from_C: 30, to_C: 34, tau_s: 1800}
room: {yaw_rate_deg_s: 0.5}
calibration: {bias_temp_C: 31}
)");
    doc["seed"] = 71 + k;
    const Result r = run("config/rigs/elbow.yaml", doc, "acc_drift");
    const Window first = window(r, 15, 315), last = window(r, 14100, 14401);
    ASSERT_GT(first.err.n, 590);
    ASSERT_GT(last.err.n, 590);
    by_estimator["free"].add(first, last);
    calibration::Calibration cal = r.cal;
    pipeline::apply(*rig.find_joint("elbow"), pipeline::fit_joint(rig, cal, r.dir + "/session.csv", "elbow", 0, 600),
                    cal);
    for (const char* smooth : {"causal", "full"}) {
      tracking::SmoothingOptions o = tracking::parse_smoothing("--smooth", smooth);
      o.motion_noise = 0.0;  // its maximum-likelihood value, as replay's default
      pipeline::Pipeline p(rig, &cal, tracking::Method::kJoint, {}, o);
      p.replay(r.dir + "/session.csv", r.dir + "/" + smooth + ".csv", {});
      const Window f = window(r, 600, 900, std::string(smooth) + ".csv"),
                   l = window(r, 14100, 14401, std::string(smooth) + ".csv");
      ASSERT_GT(f.err.n, 590);
      ASSERT_GT(l.err.n, 590);
      EXPECT_LT(f.err.rmse(), first.err.rmse()) << smooth << ", seed " << 71 + k;
      by_estimator[smooth].add(f, l);
    }
  }
  for (const auto& [estimator, w] : by_estimator) {
    const double ratio = w.last.rmse() / w.first.rmse();
    const auto [per_run_ratio, ratio_error] = mean_and_error(w.ratio);
    const auto [shift, shift_error] = mean_and_error(w.shift);
    std::printf("%s, %d runs: first rmse %.3f (%ld rows), last 5 min rmse %.3f (%ld rows): ratio %.3f "
                "(per run %.3f +- %.3f); mean error moved %+.3f +- %.3f deg\n",
                estimator.c_str(), kDriftRuns, w.first.rmse(), w.first.n, w.last.rmse(), w.last.n, ratio,
                per_run_ratio, ratio_error, shift, shift_error);
    EXPECT_LE(ratio_error, 0.025) << estimator << ": too few runs to resolve 5 %";
    EXPECT_NEAR(ratio, 1.0, 0.05) << estimator;
    // A bias that moved by 0.2 deg would change these RMSEs by under 0.5 %;
    // it is held apart, as a drift the RMSE ratio cannot see.
    EXPECT_LT(std::abs(shift), 0.2) << estimator;
  }
}

}  // namespace
}  // namespace magdot
