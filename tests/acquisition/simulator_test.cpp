#include "acquisition/sim/simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <regex>

#include "common/error.h"
#include "common/recording.h"
#include "common/results_csv.h"
#include "support/test_support.h"

namespace magdot::sim {
namespace {

Rig elbow() { return load_rig(test::source_path("config/rigs/elbow.yaml")); }
Rig shoulder() { return load_rig(test::source_path("config/rigs/shoulder.yaml")); }

Scenario scenario(const std::string& text, const Rig& rig) {
  return parse_scenario(load_yaml_text(text, "s.yaml"), "s.yaml", rig);
}

class Collect : public SimulationSink {
 public:
  void frame(const UnitFrame& f) override { frames.push_back(f); }
  std::vector<UnitFrame> frames;
};

// Issue 3: the noise of a stationary recording matches σ = 0.4 µT + 0.002·|B|.
TEST(Simulator, StationaryNoiseMatchesTheModelWithinFivePercent) {
  const Rig rig = elbow();
  const Scenario sc = scenario(R"(seed: 3
motions: {elbow: [{hold: {theta_deg: 0, duration_s: 1}}]}
calibration: {bias_s: 120, bias_temp_C: 35}
)", rig);
  Simulator sim(rig, sc);
  Collect c;
  sim.run_bias(c);
  // Per unit, sensor and axis: the spread about the mean, in units of the model's σ.
  std::map<std::string, std::vector<std::array<Eigen::Vector3d, 2>>> sums;  // sum, sum of squares
  std::map<std::string, long> n;
  for (const auto& f : c.frames) {
    auto& s = sums[f.unit];
    s.resize(f.readings.size(), {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
    for (const auto& r : f.readings) {
      s[r.sensor][0] += r.b_uT;
      s[r.sensor][1] += r.b_uT.cwiseProduct(r.b_uT);
    }
    ++n[f.unit];
  }
  double ratio_sum = 0;
  int count = 0;
  for (const auto& [unit, s] : sums) {
    const double N = n[unit];
    for (const auto& [sum, sq] : s) {
      const Eigen::Vector3d mean = sum / N;
      const double sigma = sim.sensor_model().sigma_uT(mean.norm());
      for (int a = 0; a < 3; ++a) {
        ratio_sum += (sq[a] / N - mean[a] * mean[a]) * N / (N - 1) / (sigma * sigma);
        ++count;
      }
    }
  }
  const double ratio = std::sqrt(ratio_sum / count);
  EXPECT_NEAR(ratio, 1.0, 0.05) << "measured/model noise";
}

// Issue 3: drift follows B_corr = B_raw (1 + k (T − 35)).
TEST(Simulator, ThermalDriftFollowsTheSpecFormula) {
  const Rig rig = elbow();
  const Scenario sc = scenario(R"(seed: 4
motions: {elbow: [{hold: {theta_deg: 0, duration_s: 1}}]}
sensor_errors: {k_mean_per_C: -0.002, k_sigma_per_C: 0.0005, temp_noise_C: 0}
calibration: {thermal_s: 600, thermal_from_C: 20, thermal_to_C: 40}
)", rig);
  Simulator sim(rig, sc);
  Collect c;
  sim.run_thermal(c);
  // Corrected with the true k, readings are flat in T up to noise; raw ones drift.
  const auto& errs = sim.errors("elbow_p");
  double corrected_slope = 0, raw_slope = 0;
  for (int a = 0; a < 3; ++a) {
    double st = 0, stt = 0, sc_ = 0, sct = 0, sr = 0, srt = 0, m = 0;
    for (const auto& f : c.frames) {
      if (f.unit != "elbow_p") continue;
      const SensorReading& r = f.readings[0];
      const double corr = r.b_uT[a] * (1 + errs[0].k_per_C[a] * (r.temp_C - 35));
      st += r.temp_C, stt += r.temp_C * r.temp_C, sc_ += corr, sct += corr * r.temp_C;
      sr += r.b_uT[a], srt += r.b_uT[a] * r.temp_C, ++m;
    }
    const double var_t = stt / m - (st / m) * (st / m);
    corrected_slope = std::max(corrected_slope, std::abs((sct / m - sc_ / m * st / m) / var_t));
    raw_slope = std::max(raw_slope, std::abs((srt / m - sr / m * st / m) / var_t));
  }
  EXPECT_LT(corrected_slope, 0.01);  // µT/°C: noise only
  EXPECT_GT(raw_slope, 0.3);         // µT/°C: the drift is there to correct
}

TEST(Simulator, SameSeedSameBytesOtherSeedOtherBytes) {
  const Rig rig = elbow();
  const std::string dir = test::scratch_dir("sim_seed");
  const std::string text = "seed: SEED\nclock: {offset_ms_sigma: 2, jitter_ms: 1}\ndrop_probability: 0.02\n"
                           "motions: {elbow: [{sweep: {from_deg: 0, to_deg: 90, period_s: 4}}]}\n"
                           "calibration: {bias_s: 2, thermal_s: 5}\n";
  auto with = [&](const char* seed) { return std::regex_replace(text, std::regex("SEED"), seed); };
  simulate_to_directory(rig, scenario(with("7"), rig), dir + "/a");
  simulate_to_directory(rig, scenario(with("7"), rig), dir + "/b");
  simulate_to_directory(rig, scenario(with("8"), rig), dir + "/c");
  for (const char* f : {"session.csv", "truth.csv", "poses_truth.csv", "bias.csv", "thermal.csv"}) {
    const std::string a = test::read_file(dir + "/a/" + f);
    EXPECT_GT(a.size(), 100u) << f;
    EXPECT_EQ(a, test::read_file(dir + "/b/" + f)) << f;
  }
  EXPECT_NE(test::read_file(dir + "/a/session.csv"), test::read_file(dir + "/c/session.csv"));
  // The session reads back as a valid recording of the rig.
  RawRecordingReader r(dir + "/a/session.csv", &rig);
  UnitFrame f;
  long frames = 0;
  while (r.next(f)) ++frames;
  EXPECT_GT(frames, 2 * 60);   // 4 s at 16 Hz, two units, a few dropped
  EXPECT_LT(frames, 2 * 65 + 1);
}

TEST(Simulator, ReadingsAreQuantisedAndClipped) {
  const Rig rig = elbow();
  Scenario sc = scenario("seed: 1\nmotions: {elbow: [{hold: {theta_deg: 30, duration_s: 1}}]}\n"
                         "interference: [{field_step: {t_s: 0.5, delta_uT: [0, 0, 9000]}}]\n", rig);
  Simulator sim(rig, sc);
  Collect c;
  sim.run_session(c);
  bool saw_clip = false;
  for (const auto& f : c.frames)
    for (const auto& r : f.readings)
      for (int a = 0; a < 3; ++a) {
        const double q = r.b_uT[a] / sim.sensor_model().resolution_uT[a];
        EXPECT_NEAR(q, std::round(q), 1e-6);
        EXPECT_LE(std::abs(r.b_uT[a]), sim.sensor_model().range_uT[a] + 1e-9);
        saw_clip |= f.t_s >= 0.5 && a == 2 && std::abs(r.b_uT[a]) >= sim.sensor_model().full_scale_uT(a) - 0.2;
      }
  EXPECT_TRUE(saw_clip);
}

struct BadScenario {
  const char* name;
  std::string text;
  std::string expected;
};
void PrintTo(const BadScenario& b, std::ostream* os) { *os << b.name; }
class ScenarioBad : public ::testing::TestWithParam<BadScenario> {};

TEST_P(ScenarioBad, IsRefusedNamingTheKey) {
  const Rig rig = shoulder();
  std::string msg = "(no error)";
  try {
    scenario(GetParam().text, rig);
  } catch (const Error& e) {
    msg = e.what();
  }
  EXPECT_TRUE(std::regex_search(msg, std::regex(GetParam().expected))) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos);
}

const char* kMotion = "motions: {shoulder: [{random: {duration_s: 5, theta_min_deg: 10, theta_max_deg: 50}}]}\n";

INSTANTIATE_TEST_SUITE_P(
    Cases, ScenarioBad,
    ::testing::Values(
        BadScenario{"no_motions", "seed: 1\n", "^s\\.yaml:1: motions: missing"},
        BadScenario{"unknown_joint", "motions: {knee: [{hold: {theta_deg: 1, duration_s: 1}}]}\n",
                    "^s\\.yaml:1: motions\\.knee: unknown joint 'knee'"},
        BadScenario{"unknown_key", std::string("colour: red\n") + kMotion, "^s\\.yaml:1: colour: unknown key"},
        BadScenario{"rate_too_high", std::string("rate_hz: 500\n") + kMotion, "^s\\.yaml:1: rate_hz: must be at most 200"},
        BadScenario{"rate_text", std::string("rate_hz: fast\n") + kMotion, "^s\\.yaml:1: rate_hz: not a number: 'fast'"},
        BadScenario{"bad_motion", "motions:\n  shoulder:\n    - twirl: {duration_s: 1}\n",
                    "^s\\.yaml:3: motions\\.shoulder\\[0\\]: unknown motion 'twirl'"},
        BadScenario{"gait_on_2dof", "motions:\n  shoulder:\n    - gait: {style: walk, duration_s: 5}\n",
                    "^s\\.yaml:3: motions\\.shoulder\\[0\\]\\.gait: gait is for 1-DoF"},
        BadScenario{"segment_unknown_key", "motions:\n  shoulder:\n    - hold: {theta_deg: 5, duration_s: 2, ramp: 1}\n",
                    "^s\\.yaml:3: motions\\.shoulder\\[0\\]\\.hold\\.ramp: unknown key \\(expected one of theta_deg, "
                    "phi_deg, duration_s, ramp_s\\)"},
        BadScenario{"sweep_unknown_key", "motions:\n  shoulder:\n    - sweep: {from_deg: 0, to_deg: 10, period_s: 2, cycle: 3}\n",
                    "^s\\.yaml:3: motions\\.shoulder\\[0\\]\\.sweep\\.cycle: unknown key"},
        BadScenario{"missing_period", "motions:\n  shoulder:\n    - sweep: {from_deg: 0, to_deg: 10}\n",
                    "^s\\.yaml:3: motions\\.shoulder\\[0\\]\\.sweep\\.period_s: missing"},
        BadScenario{"negative_duration", "motions:\n  shoulder:\n    - hold: {theta_deg: 5, duration_s: -1}\n",
                    "motions\\.shoulder\\[0\\]\\.hold\\.duration_s: must be > 0"},
        BadScenario{"bad_profile", std::string(kMotion) + "temperature: {profile: sauna}\n",
                    "^s\\.yaml:2: temperature\\.profile: must be constant, ramp or warmup"},
        BadScenario{"drop_one", std::string(kMotion) + "drop_probability: 1.5\n",
                    "^s\\.yaml:2: drop_probability: must be below 1"},
        BadScenario{"bad_interference", std::string(kMotion) + "interference:\n  - laser: {}\n",
                    "^s\\.yaml:3: interference\\[0\\]: unknown interference 'laser'"},
        BadScenario{"dipole_no_moment", std::string(kMotion) + "interference:\n  - dipole: {path: [[0, 0, 0, 100]]}\n",
                    "^s\\.yaml:3: interference\\[0\\]\\.dipole\\.moment_Am2: missing"},
        BadScenario{"dipole_path_order",
                    std::string(kMotion) + "interference:\n  - dipole: {moment_Am2: [0, 0, 1e-3], path: [[5, 0, 0, 100], [2, 0, 0, 60]]}\n",
                    "^s\\.yaml:3: interference\\[0\\]\\.dipole\\.path\\[1\\]: waypoints must be in time order"},
        BadScenario{"kinematics_joint", std::string(kMotion) + "kinematics: {elbow: {D_mm: 30}}\n",
                    "^s\\.yaml:2: kinematics\\.elbow: unknown joint 'elbow'"},
        BadScenario{"noise_text", std::string(kMotion) + "noise: maybe\n", "^s\\.yaml:2: noise: expected true or false"}),
    [](const auto& info) { return std::string(info.param.name); });

// Every shipped scenario parses with one of the shipped rigs: the keys the
// parser refuses are none that a shipped file uses.
TEST(Scenario, EveryShippedScenarioParsesWithOneOfTheShippedRigs) {
  std::vector<Rig> rigs;
  for (const auto& e : std::filesystem::directory_iterator(test::source_path("config/rigs")))
    rigs.push_back(load_rig(e.path().string()));
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(test::source_path("config/scenarios"))) {
    if (e.path().extension() != ".yaml") continue;
    ++files;
    std::vector<std::string> refusals;
    for (const Rig& rig : rigs) {
      try {
        parse_scenario(load_yaml_file(e.path().string()), e.path().string(), rig);
        refusals.clear();
        break;
      } catch (const Error& err) {
        refusals.push_back(err.what());
      }
    }
    EXPECT_TRUE(refusals.empty()) << e.path() << ": " << ::testing::PrintToString(refusals);
  }
  EXPECT_GE(files, 10);
}

TEST(Kinematics, CanonicalHingeMatchesSpec) {
  JointGeometry g;
  g.dof = 1;
  const Pose p0 = g.relative_pose({0, 0});
  EXPECT_TRUE(p0.t.isApprox(Eigen::Vector3d(0, 36, 0)));
  EXPECT_NEAR(hinge_angle_deg(p0.R), 0.0, 1e-12);
  const Pose p = g.relative_pose({73.5, 0});
  EXPECT_NEAR(hinge_angle_deg(p.R), 73.5, 1e-12);
  // The hinge axis (−h, D/2, z) is fixed by the motion.
  const Eigen::Vector3d c(-25, 18, 0);
  EXPECT_NEAR((p.t - c).norm(), (p0.t - c).norm(), 1e-9);
}

TEST(Kinematics, BallJointLimbPointsAtThetaPhi) {
  JointGeometry g;
  g.dof = 2;
  g.twist_deg = 17;
  for (double th : {10.0, 45.0, 80.0})
    for (double ph : {-170.0, -30.0, 0.0, 95.0}) {
      const Angles b = ball_angles_deg(g.relative_pose({th, ph}).R * Eigen::Vector3d::UnitZ());
      EXPECT_NEAR(b.theta_deg, th, 1e-9);
      EXPECT_NEAR(b.phi_deg, ph, 1e-9);
    }
}

}  // namespace
}  // namespace magdot::sim

namespace magdot::sim {
namespace {

TEST(Scenarios, ShippedScenariosLoadWithTheirRigs) {
  const std::vector<std::pair<std::string, std::string>> pairs = {
      {"elbow", "elbow_sweep"}, {"elbow", "elbow_thermal"}, {"elbow", "elbow_interference"},
      {"shoulder", "shoulder_random"}, {"knee", "knee_gait"}, {"body", "body_walk"}};
  for (const auto& [rig_name, sc_name] : pairs) {
    const Rig rig = load_rig(test::source_path("config/rigs/" + rig_name + ".yaml"));
    const Scenario sc = load_scenario(test::source_path("config/scenarios/" + sc_name + ".yaml"), rig);
    EXPECT_GT(sc.duration_s, 10.0) << sc_name;
    EXPECT_EQ(sc.motions.size(), rig.joints.size()) << sc_name;
    Simulator sim(rig, sc);  // builds the body and draws the sensor errors
    EXPECT_GT(sim.frames_per_unit(), 100) << sc_name;
  }
}

TEST(Scenarios, BodyRunsEveryUnitEveryFrame) {
  const Rig rig = load_rig(test::source_path("config/rigs/body.yaml"));
  YAML::Node doc = load_yaml_file(test::source_path("config/scenarios/body_walk.yaml"));
  doc["duration_s"] = 0.05;
  const Scenario sc = parse_scenario(doc, "body_walk", rig);
  Simulator sim(rig, sc);
  Collect c;
  sim.run_session(c);
  ASSERT_EQ(c.frames.size(), 6 * rig.units.size());  // t = 0, 0.01 .. 0.05 s
  for (const auto& f : c.frames) EXPECT_EQ(f.readings.size(), 10u);
}

}  // namespace
}  // namespace magdot::sim
