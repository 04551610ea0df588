// Beyond the per-frame bound, end to end with the tool: the elbow sweep
// simulated and calibrated like the main job, the joint calibrated from its
// first 15 s (`magdot calibrate joint`), then replayed with the joint model
// and each motion filter, against the truth and against the bound of each
// estimator's own model (`magdot crlb --model … --smooth …`).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "common/calibration_file.h"
#include "common/geometry.h"
#include "support/test_support.h"

namespace magdot {
namespace {

// The figure in `column` (from 1) of the first data row of a table.
double figure(const std::string& table, int column) {
  std::istringstream in(table);
  std::string line;
  std::getline(in, line);  // the header
  std::getline(in, line);
  std::istringstream row(line);
  std::string field;
  for (int c = 0; c < column; ++c) row >> field;
  return std::stod(field);
}

struct Replayed {
  double rmse, within_2sigma;
  std::string motion_noise;  // of the filter, as replay printed it
  double rmse_phi = 0.0;     // a 2-DoF joint's
};

// The figure in `column` of data row `row` (from 1) of a table.
double figure_at(const std::string& table, int row, int column) {
  std::istringstream in(table);
  std::string line;
  for (int r = 0; r <= row; ++r) std::getline(in, line);
  std::istringstream fields(line);
  std::string field;
  for (int c = 0; c < column; ++c) fields >> field;
  return std::stod(field);
}

Replayed replay(const test::CalibratedSession& s, const std::string& model, const std::string& smooth,
               const std::string& skip_s = "15", const std::vector<std::string>& extra = {}) {
  const std::string out = s.dir + "/" + model + "-" + smooth + (extra.empty() ? "" : "-windows") + ".csv";
  std::vector<std::string> args = {"replay", "--rig", s.rig, "--cal", s.cal, "--input", s.session, "--model", model,
                                   "--smooth", smooth, "--out", out};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = test::run_magdot(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  Replayed run{};
  const size_t at = r.out.find("motion noise ");
  if (at != std::string::npos) run.motion_noise = r.out.substr(at + 13, r.out.find(' ', at + 13) - at - 13);
  const auto e = test::run_magdot({"eval", "--truth", s.truth, "--angles", out, "--skip", skip_s});
  EXPECT_EQ(e.exit_code, 0) << e.err;
  run.rmse = figure(e.out, 4);
  if (e.out.find("phi") != std::string::npos) run.rmse_phi = figure_at(e.out, 2, 4);
  run.within_2sigma = std::stod(e.out.substr(e.out.rfind(' ', e.out.rfind('%')) + 1)) / 100.0;
  std::printf("%s %s: rmse %.3f°, within 2σ %.1f%%%s\n", model.c_str(), smooth.c_str(), run.rmse,
              100 * run.within_2sigma, run.motion_noise.empty() ? "" : (", q " + run.motion_noise).c_str());
  return run;
}

double bound(const test::CalibratedSession& s, const std::vector<std::string>& extra) {
  std::vector<std::string> args = {"crlb", "--rig", s.rig, "--scenario", s.scenario};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = test::run_magdot(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return figure(r.out, 3);
}

// The filter's own bound, as docs/accuracy.md gives it: the joint model
// with one field and the filter's prior, the motion noise of the replay's
// 20 s windows; θ and φ.
const std::vector<std::string> kWindows = {"--motion-noise-window", "20"};
std::pair<double, double> own_bound(const test::CalibratedSession& s, const std::string& smooth, const Replayed& r,
                                    const std::string& skip_s) {
  std::vector<std::string> args = {"crlb", "--rig", s.rig, "--scenario", s.scenario, "--model", "joint+field",
                                   "--smooth", smooth, "--skip", skip_s, "--motion-noise", r.motion_noise};
  args.insert(args.end(), kWindows.begin(), kWindows.end());
  const auto b = test::run_magdot(args);
  EXPECT_EQ(b.exit_code, 0) << b.err;
  std::istringstream in(b.out);
  std::string line, field;
  std::getline(in, line);  // the header
  std::getline(in, line);
  std::istringstream row(line);
  for (int c = 0; c < 5; ++c) row >> field;
  return {figure(b.out, 3), field == "-" ? 0.0 : std::stod(field)};
}

// A shipped scenario simulated and calibrated like the main job, then its
// joint calibrated from the first 15 s (`calibrate joint --to 15`).
test::CalibratedSession with_joint_calibrated(const std::string& name, const std::string& rig,
                                              const std::string& scenario, const std::string& joint) {
  const auto s = test::simulate_and_calibrate(name, rig, test::read_file(test::source_path(scenario)));
  const auto cal = test::run_magdot({"calibrate", "joint", "--rig", s.rig, "--cal", s.cal, "--input", s.session,
                                     "--joint", joint, "--to", "15", "--out", s.cal});
  EXPECT_EQ(cal.exit_code, 0) << cal.err;
  std::printf("%s", cal.out.c_str());
  EXPECT_NE(cal.out.find("refined on the readings"), std::string::npos) << cal.out;
  return s;
}

TEST(JointModel, TheCalibratedHingeAndTheSmootherGoBeyondTheFreeBound) {
  const auto s = with_joint_calibrated("joint_model_elbow", "config/rigs/elbow.yaml",
                                       "config/scenarios/elbow_sweep.yaml", "elbow");
  const double free_bound = bound(s, {"--model", "free"});
  const double field_bound = bound(s, {"--model", "joint+field"});
  const Replayed free = replay(s, "free", "none");
  const Replayed joint = replay(s, "joint", "none");
  const Replayed causal = replay(s, "joint", "causal");
  const Replayed full = replay(s, "joint", "full");
  const double causal_bound = bound(s, {"--model", "joint+field", "--smooth", "causal", "--motion-noise", causal.motion_noise});
  const double full_bound = bound(s, {"--model", "joint+field", "--smooth", "full", "--motion-noise", full.motion_noise});
  std::printf("bounds: free %.3f, joint+field %.3f, causal %.3f, full %.3f\n", free_bound, field_bound, causal_bound,
              full_bound);
  EXPECT_LT(free.rmse, 1.15 * free_bound);
  // The joint model's per-frame solve reaches its own bound.
  EXPECT_LT(joint.rmse, 1.15 * field_bound);
  EXPECT_LT(joint.rmse, free.rmse);
  // The filters beyond the free per-frame bound, and within reach of their own.
  EXPECT_LT(causal.rmse, 0.85 * free_bound);
  EXPECT_LT(full.rmse, 0.6 * free_bound);
  EXPECT_LT(causal.rmse, 1.15 * causal_bound);
  EXPECT_LT(full.rmse, 1.15 * full_bound);
  // σ stays honest: the per-frame bound and the filter's posterior.
  for (const Replayed* r : {&joint, &causal}) {
    EXPECT_GT(r->within_2sigma, 0.90);
    EXPECT_LT(r->within_2sigma, 0.99);
  }
}

// The knee gait's first 15 s of walking (67°): the kinematics fitted to the
// free solve's poses carry its biases (the axis 0.6° off, the centre
// 0.55 mm), which bent the joint model's angle (mean +0.47°, 1.588° RMSE
// against a joint+field bound of 1.280°); refined on the readings, the joint
// model is within 1.15 × its bound and without the bend.
TEST(JointModel, TheKneesKinematicsRefinedOnTheReadingsLeaveNoBend) {
  const auto s = with_joint_calibrated("joint_model_knee", "config/rigs/knee.yaml", "config/scenarios/knee_gait.yaml",
                                       "knee");
  const double field_bound = bound(s, {"--model", "joint+field"});
  const Replayed joint = replay(s, "joint", "none");
  const auto e = test::run_magdot({"eval", "--truth", s.truth, "--angles", s.dir + "/joint-none.csv", "--skip", "15"});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const double mean = figure(e.out, 5);
  std::printf("joint+field bound %.3f, mean error %.3f°\n", field_bound, mean);
  EXPECT_LT(joint.rmse, 1.15 * field_bound);
  EXPECT_LT(std::abs(mean), 0.15);
  EXPECT_GT(joint.within_2sigma, 0.93);
}

// The knee walks, jogs and runs a minute each: their maximum-likelihood
// motion noise differs 10×. A q per 20 s window (`--motion-noise-window 20`)
// brings each filter within 1.15 × the bound of its own prior, the same
// windows' q (`crlb --motion-noise Q1,Q2,... --motion-noise-window 20`); the
// causal filter, which has no later frames to lean on, beats the one with a
// single q for the whole recording by over 10 %.
TEST(JointModel, TheKneesFiltersWithAMotionNoisePerWindowReachTheirOwnBound) {
  const auto s = with_joint_calibrated("joint_model_knee_windows", "config/rigs/knee.yaml",
                                       "config/scenarios/knee_gait.yaml", "knee");
  const std::vector<std::string> window = {"--motion-noise-window", "20"};
  for (const std::string smooth : {"causal", "full"}) {
    const Replayed one = replay(s, "joint", smooth), windows = replay(s, "joint", smooth, "15", window);
    EXPECT_NE(windows.motion_noise.find(','), std::string::npos) << windows.motion_noise;
    const std::vector<std::string> common = {"--model", "joint+field", "--smooth", smooth, "--skip", "15"};
    std::vector<std::string> args = common;
    args.insert(args.end(), {"--motion-noise", windows.motion_noise});
    args.insert(args.end(), window.begin(), window.end());
    const double own = bound(s, args);
    args = common;
    args.insert(args.end(), {"--motion-noise", one.motion_noise});
    const double own_one = bound(s, args);
    std::printf("%s: one q %.3f° (its bound %.3f°), per window %.3f° (its bound %.3f°)\n", smooth.c_str(), one.rmse,
                own_one, windows.rmse, own);
    if (smooth == "causal") {
      EXPECT_LT(windows.rmse, 0.9 * one.rmse);
    }
    EXPECT_LT(windows.rmse, 1.15 * own);
    EXPECT_GT(windows.within_2sigma, 0.93);
  }
}

// Real magnets, off the rig's by their tolerances (knee_gait_real): with the
// rig's magnets the kinematics refined on the readings take up part of the
// magnets' error, but the smoother stays worse (0.80° against 0.63°); with the
// magnets fitted in the same 15 s (`--fit-magnets`) both filters go beyond
// the free bound as issue 15 asks (causal under 0.85 ×, full under 0.6 ×)
// with an honest σ.
TEST(JointModel, FittedMagnetsTakeRealMagnetsBeyondTheFreeBound) {
  const auto s = test::simulate_and_calibrate(
      "joint_model_knee_real", "config/rigs/knee.yaml",
      test::read_file(test::source_path("config/scenarios/knee_gait_real.yaml")));
  const double free_bound = bound(s, {"--model", "free"});
  std::map<std::string, std::map<std::string, Replayed>> runs;
  for (const bool fit : {false, true}) {
    test::CalibratedSession c = s;
    c.cal = s.dir + (fit ? "/fitted.yaml" : "/rigs.yaml");
    std::vector<std::string> args = {"calibrate", "joint", "--rig", s.rig, "--cal", s.cal, "--input", s.session,
                                     "--joint", "knee", "--to", "15", "--out", c.cal};
    if (fit) args.push_back("--fit-magnets");
    const auto cal = test::run_magdot(args);
    ASSERT_EQ(cal.exit_code, 0) << cal.err;
    std::printf("%s", cal.out.c_str());
    if (fit) {
      EXPECT_NE(cal.out.find("magnet of knee_p:"), std::string::npos) << cal.out;
      // A hinge's magnets and kinematics are fitted together after the free bundle.
      EXPECT_NE(cal.out.find("magnets and kinematics fitted together on the joint's model"), std::string::npos)
          << cal.out;
      EXPECT_NE(test::read_file(c.cal).find("position_mm"), std::string::npos) << test::read_file(c.cal);
    }
    for (const char* smooth : {"none", "causal", "full"}) runs[fit ? "fit" : "rig"][smooth] = replay(c, "joint", smooth);
  }
  std::printf("free bound %.3f\n", free_bound);
  EXPECT_LT(runs["fit"]["full"].rmse, 0.9 * runs["rig"]["full"].rmse);
  EXPECT_GT(runs["fit"]["full"].within_2sigma, 0.90);
  EXPECT_LT(runs["fit"]["causal"].rmse, 0.85 * free_bound);
  EXPECT_LT(runs["fit"]["full"].rmse, 0.6 * free_bound);
  EXPECT_GT(runs["fit"]["none"].within_2sigma, 0.90);
}

// Real magnets and skin deformation (`*_real_skin`: the distal unit turns on
// the skin by 10 % of the flexion): the joint and its magnets calibrated from
// 14-29 s, then the skin from the holds before it. The joint calibration
// finds the unit's skin turn, and the model's angle is the bone's arc; fitted
// with the joint model, the skin's zero and scale are those of that angle,
// and both filters go beyond the free bound, here taken to the bone's angle
// as the output is (skin scale / (1 + skin turn)). Fitted before the joint
// (with the free solve's angle) they are not, and `calibrate joint` says so.
void skin_after_the_joint(const std::string& name, const std::string& rig, const std::string& scenario,
                          const std::string& joint_id) {
  const auto s = test::simulate_and_calibrate(name, rig, test::read_file(test::source_path(scenario)));
  auto calibrate = [&](const std::string& cal, std::vector<std::string> args) {
    args.insert(args.end(), {"--rig", s.rig, "--input", s.session, "--joint", joint_id, "--out", cal});
    const auto r = test::run_magdot(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::printf("%s", r.out.c_str());
    return r;
  };
  const std::vector<std::string> joint = {"calibrate", "joint", "--from", "14", "--to", "29", "--fit-magnets"};
  const std::vector<std::string> skin = {"calibrate", "skin", "--zero", "1:5", "--landmark", "9:13:90"};
  auto with = [](std::vector<std::string> v, const std::string& cal) {
    v.insert(v.end(), {"--cal", cal});
    return v;
  };
  auto number_after = [](const std::string& text, const std::string& key) {
    const size_t at = text.find(key);
    EXPECT_NE(at, std::string::npos) << key << " in " << text;
    return at == std::string::npos ? 0.0 : std::stod(text.substr(at + key.size()));
  };
  test::CalibratedSession after = s, before = s;
  after.cal = s.dir + "/skin_after.yaml";
  before.cal = s.dir + "/skin_before.yaml";
  const double turn = number_after(calibrate(after.cal, with(joint, s.cal)).out, "skin turn ");
  EXPECT_NEAR(turn, 0.1, 0.03);  // the simulator's 10 %
  const double scale = number_after(calibrate(after.cal, with(skin, after.cal)).out, "scale ");
  calibrate(before.cal, with(skin, s.cal));
  const auto told = calibrate(before.cal, with(joint, before.cal));
  EXPECT_NE(told.err.find("the skin correction of joint '" + joint_id + "' was fitted before its model"),
            std::string::npos)
      << told.err;
  const double free_bound = scale / (1.0 + turn) * bound(s, {"--model", "free"});
  const Replayed causal = replay(after, "joint", "causal", "29"), full = replay(after, "joint", "full", "29");
  const Replayed full_before = replay(before, "joint", "full", "29");
  std::printf("free bound %.3f (skin scale %.4f, skin turn %.4f)\n", free_bound, scale, turn);
  EXPECT_LT(causal.rmse, 0.85 * free_bound);
  EXPECT_LT(full.rmse, 0.6 * free_bound);
  EXPECT_GT(full_before.rmse, free_bound);
  // Each filter within 1.15 × its own model's bound (issue 15), the bone's
  // angle's with the skin's turn known, as docs/accuracy.md runs them.
  for (const std::string smooth : {"causal", "full"}) {
    const Replayed r = replay(after, "joint", smooth, "29", kWindows);
    const double own = own_bound(s, smooth, r, "29").first;
    std::printf("%s: %.3f° against its own bound %.3f° (%.2f ×)\n", smooth.c_str(), r.rmse, own, r.rmse / own);
    EXPECT_LT(r.rmse, 1.15 * own) << smooth;
  }
}

TEST(JointModel, TheSkinFittedWithTheJointModelKeepsTheFiltersBeyondTheFreeBound) {
  skin_after_the_joint("joint_model_elbow_skin", "config/rigs/elbow.yaml",
                       "config/scenarios/elbow_sweep_real_skin.yaml", "elbow");
}

TEST(JointModel, TheKneesSkinTurnKeepsItsFiltersBeyondTheFreeBound) {
  skin_after_the_joint("joint_model_knee_skin", "config/rigs/knee.yaml", "config/scenarios/knee_gait_real_skin.yaml",
                       "knee");
}

// The shoulder with real magnets and skin deformation
// (shoulder_random_real_skin: its unit sits 3° off and turns on the skin by
// 10 % of θ about x). The joint calibration finds the skin turn (0.1 about
// x, within 0.02 and 15°), and with it the joint model's rotation is the
// bone's: the skin from the holds takes the unit's mounting off, φ at the
// landmark (9-13 s, θ 90°, φ 0°) comes within 1.5° before its offset is
// taken, and the smoother's θ and φ go beyond the free bound (0.6 ×).
TEST(JointModel, ABallJointsSkinTurnAndMountingComeOffItsAngles) {
  const auto s = test::simulate_and_calibrate(
      "joint_model_shoulder_skin", "config/rigs/shoulder.yaml",
      test::read_file(test::source_path("config/scenarios/shoulder_random_real_skin.yaml")));
  const auto joint = test::run_magdot({"calibrate", "joint", "--rig", s.rig, "--cal", s.cal, "--input", s.session,
                                       "--joint", "shoulder", "--from", "14", "--to", "29", "--fit-magnets", "--out",
                                       s.cal});
  ASSERT_EQ(joint.exit_code, 0) << joint.err;
  std::printf("%s", joint.out.c_str());
  // A ball joint's magnets stay the free bundle's (docs/calibration.md).
  EXPECT_EQ(joint.out.find("fitted together"), std::string::npos) << joint.out;
  const JointKinematics model = calibration::load_calibration(s.cal).joint_models.at("shoulder");
  EXPECT_NEAR(model.skin_turn, 0.1, 0.02);
  EXPECT_LT(angle_between_deg(model.skin_axis_s2, Eigen::Vector3d::UnitX()), 15.0) << model.skin_axis_s2.transpose();
  const std::string cal = s.dir + "/skin.yaml";
  const auto skin = test::run_magdot({"calibrate", "skin", "--rig", s.rig, "--cal", s.cal, "--input", s.session,
                                      "--joint", "shoulder", "--zero", "1:5", "--landmark", "9:13:90:0", "--out", cal});
  ASSERT_EQ(skin.exit_code, 0) << skin.err;
  std::printf("%s", skin.out.c_str());
  EXPECT_NE(skin.out.find("the unit's mounting from the zero hold"), std::string::npos) << skin.out;
  EXPECT_LT(std::abs(calibration::load_calibration(cal).joints.at("shoulder").phi_zero_deg), 1.5) << skin.out;
  // The turn's θ is the bone's: its limb axis is the rig's taken back through
  // the mounting (the scenario's 3°, of which some tilts the limb).
  EXPECT_NE(skin.out.find("the skin turn's limb axis the bone's"), std::string::npos) << skin.out;
  const calibration::Calibration fitted = calibration::load_calibration(cal);
  const Eigen::Vector3d limb = fitted.joint_models.at("shoulder").limb_axis_s2;
  const Eigen::Vector3d mounted = fitted.joints.at("shoulder").mount_R->transpose() * Eigen::Vector3d::UnitZ();
  EXPECT_LT(angle_between_deg(limb, mounted), 0.2) << limb.transpose();
  EXPECT_GT(angle_between_deg(limb, Eigen::Vector3d::UnitZ()), 0.2) << limb.transpose();
  const std::string out = s.dir + "/full.csv";
  const auto r = test::run_magdot({"replay", "--rig", s.rig, "--cal", cal, "--input", s.session, "--model", "joint",
                                   "--smooth", "full", "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto e = test::run_magdot({"eval", "--truth", s.truth, "--angles", out, "--skip", "29"});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  std::printf("%s", e.out.c_str());
  const auto b = test::run_magdot({"crlb", "--rig", s.rig, "--scenario", s.scenario, "--skip", "29"});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const double theta_bound = figure(b.out, 3), phi_bound = figure(b.out, 5);
  std::printf("free bound %.3f/%.3f\n", theta_bound, phi_bound);
  std::istringstream rows(e.out);
  std::string line, joint_id, angle, n;
  std::getline(rows, line);
  for (double bound : {theta_bound, phi_bound}) {
    double rmse = 0.0;
    rows >> joint_id >> angle >> n >> rmse;
    std::getline(rows, line);
    EXPECT_LT(rmse, 0.6 * bound) << angle;
  }
  // Against its own model's bound (issue 15: within 1.15 ×), as
  // docs/accuracy.md runs the filters; with the sensors' turns left on the
  // readings the smoother's θ was 1.29 × (docs/calibration.md).
  test::CalibratedSession calibrated = s;
  calibrated.cal = cal;
  for (const std::string smooth : {"causal", "full"}) {
    const Replayed f = replay(calibrated, "joint", smooth, "29", kWindows);
    const auto [theta, phi] = own_bound(s, smooth, f, "29");
    std::printf("%s: θ %.3f° (%.2f × its own bound %.3f°), φ %.3f° (%.2f × %.3f°)\n", smooth.c_str(), f.rmse,
                f.rmse / theta, theta, f.rmse_phi, f.rmse_phi / phi, phi);
    EXPECT_LT(f.rmse, 1.15 * theta) << smooth;
    EXPECT_LT(f.rmse_phi, 1.15 * phi) << smooth;
  }
}

TEST(JointModel, AMotionThatDoesNotExciteTheJointIsRefusedByName) {
  // The elbow held still for 6 s, then swept once: its first 5 s do not turn it.
  const auto s = test::simulate_and_calibrate("joint_model_refused", "config/rigs/elbow.yaml",
                                              "seed: 3\nrate_hz: 16\nmotions:\n  elbow:\n"
                                              "    - hold: {theta_deg: 40, duration_s: 6}\n"
                                              "    - sweep: {from_deg: 0, to_deg: 120, period_s: 10, cycles: 1}\n"
                                              "temperature: {profile: constant, value_C: 35}\n");
  const auto r = test::run_magdot({"calibrate", "joint", "--rig", s.rig, "--cal", s.cal, "--input", s.session,
                                   "--joint", "elbow", "--to", "5", "--out", s.dir + "/refused.yaml"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("joint 'elbow': the hinge turned through"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--joint"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::ifstream(s.dir + "/refused.yaml").good());
}

// Placement design on the body's hips: the search finds the distal unit
// turned to the hips' working direction (θ 75–105°, φ ±5° in the walk: θ0
// 90°), and with it a bound several times below the rig's placement.
TEST(Place, TheHipsPlacementFromTheSearchCutsTheirBound) {
  // The body's hips as they were before the search: limb axis z, the units
  // face to face with the leg straight (config/rigs/body.yaml says so).
  std::string text = test::read_file(test::source_path("config/rigs/body.yaml"));
  for (const char* hip : {"  - id: hip_l\n", "  - id: hip_r\n"}) {
    const auto at = text.find("limb_axis_in_distal: [-1, 0, 0]", text.find(hip));
    ASSERT_NE(at, std::string::npos) << hip;
    text.replace(at, std::string("limb_axis_in_distal: [-1, 0, 0]").size(), "limb_axis_in_distal: [0, 0, 1]");
  }
  const std::string straight = test::scratch_dir("place_hips") + "/body_straight_hips.yaml";
  test::write_file(straight, text);
  const auto r = test::run_magdot({"place", "--rig", straight, "--motion",
                                   test::source_path("config/scenarios/body_walk.yaml"), "--joint", "hip_l", "--top",
                                   "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::printf("%s", r.out.c_str());
  std::istringstream in(r.out);
  std::string line, label;
  std::getline(in, line);
  std::getline(in, line);
  double given[9], best[9];
  std::getline(in, line);
  std::istringstream g(line);
  g >> label;
  for (double& v : given) g >> v;
  ASSERT_EQ(label, "given");
  std::getline(in, line);
  std::istringstream b(line);
  b >> label;
  for (double& v : best) b >> v;
  ASSERT_EQ(label, "#1");
  // Columns: D, h, θ0, φ0, σθ, σφ, × given, gap.
  EXPECT_GT(given[4], 5.0);  // the rig's hips: about 7.4°
  EXPECT_DOUBLE_EQ(best[2], 90.0);
  EXPECT_LT(best[4], given[4] / 4);
  EXPECT_LT(best[6], 0.25);
  EXPECT_GE(best[7], 30.0);

  const auto bad = test::run_magdot({"place", "--rig", test::source_path("config/rigs/body.yaml"), "--motion",
                                     test::source_path("config/scenarios/body_walk.yaml"), "--joint", "hip_l",
                                     "--d-mm", "60:30"});
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("--d-mm"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;

  // The shipped body has the search's turn at its own D and h.
  const auto shipped = test::run_magdot({"place", "--rig", test::source_path("config/rigs/body.yaml"), "--motion",
                                         test::source_path("config/scenarios/body_walk.yaml"), "--joint", "hip_l",
                                         "--top", "1"});
  ASSERT_EQ(shipped.exit_code, 0) << shipped.err;
  std::istringstream sh(shipped.out);
  for (int i = 0; i < 3; ++i) std::getline(sh, line);
  std::istringstream sg(line);
  sg >> label;
  for (double& v : given) sg >> v;
  ASSERT_EQ(label, "given") << shipped.out;
  EXPECT_LT(given[4], 2.0) << shipped.out;
  EXPECT_LT(given[5], 1.5) << shipped.out;
}

}  // namespace
}  // namespace magdot
