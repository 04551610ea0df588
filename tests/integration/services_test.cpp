// The DDS services as real processes on this host: acquisition replays a
// simulated elbow session, calibration and tracking run as in deployment,
// `magdot echo` records the joint angles. The live stream must carry every
// frame and give the numbers `magdot replay` gives offline.
#include <gtest/gtest.h>
#include <sched.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>

#include <Eigen/Core>

#include "common/csv.h"
#include "common/geometry.h"
#include "common/results_csv.h"
#include "support/test_support.h"

namespace magdot::test {
namespace {

// One domain per test process, so concurrent test binaries do not meet.
std::string domain() { return std::to_string(150 + ::getpid() % 80); }

// A short elbow session, calibrated like the main job.
const CalibratedSession& elbow() {
  static const CalibratedSession e = elbow_sweep("services", 11, 6, 2);
  return e;
}

TEST(Services, LiveAnglesMatchReplayAndNothingIsLost) {
  const CalibratedSession& e = elbow();
  const std::string live = e.dir + "/live.csv", offline = e.dir + "/offline.csv";
  const RunResult rep = run_magdot({"replay", "--rig", e.rig, "--cal", e.cal, "--input", e.session, "--out", offline,
                                    "--summary", e.dir + "/replay_summary.txt"});
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  const long recorded = count_in(read_file(e.dir + "/replay_summary.txt"), "replay", "received");

  const std::string d = domain();
  // Each stage waits for its reader downstream before taking input, so no
  // sample is published before someone listens.
  const std::string poses = e.dir + "/live_poses.csv", status = e.dir + "/status.csv";
  Process pose_echo("magdot", {"echo", "magdot/magnet_pose", "--domain", d, "--idle", "2", "--timeout", "120", "--out", poses});
  Process status_echo("magdot", {"echo", "magdot/status", "--domain", d, "--timeout", "120", "--out", status});
  Process echo("magdot", {"echo", "magdot/joint_angles", "--domain", d, "--idle", "2", "--timeout", "120", "--out", live});
  // Replayed as fast as possible, frames may come further out of order.
  Process tracking("magdot-tracking", {"--rig", e.rig, "--domain", d, "--wait-subscribers", "1", "--reorder-window", "5"});
  // Tracking waits for its angles' reader only: the pose recorder says when
  // it hears tracking's pose writer, before any frame is sent.
  ASSERT_TRUE(pose_echo.wait_for_output("matched a writer of magdot/magnet_pose", 60)) << pose_echo.output();
  Process calibration("magdot-calibration", {"--rig", e.rig, "--cal", e.cal, "--domain", d, "--wait-subscribers", "1"});
  Process acquisition("magdot-acquisition",
                      {"--rig", e.rig, "--input", e.session, "--speed", "0", "--domain", d, "--wait-subscribers", "1"});
  const RunResult acq = acquisition.finish();
  ASSERT_EQ(acq.exit_code, 0) << acq.err;
  const RunResult ech = echo.finish();
  ASSERT_EQ(ech.exit_code, 0) << ech.err;
  const RunResult trk = tracking.finish(true), cal = calibration.finish(true);
  ASSERT_EQ(pose_echo.finish().exit_code, 0);
  status_echo.finish(true);
  ASSERT_EQ(trk.exit_code, 0) << trk.err;
  ASSERT_EQ(cal.exit_code, 0) << cal.err;

  const long frames = count_in(acq.err, "acquisition", "published");
  EXPECT_EQ(frames, recorded);
  EXPECT_GT(frames, 1000);  // two units, 12 s at 50 Hz
  EXPECT_EQ(count_in(cal.err, "calibration", "received"), frames) << cal.err;
  EXPECT_EQ(count_in(cal.err, "calibration", "published"), frames) << cal.err;
  EXPECT_EQ(count_in(trk.err, "tracking", "received"), frames) << trk.err;
  EXPECT_EQ(count_in(trk.err, "tracking", "refused"), 0) << trk.err;
  EXPECT_EQ(count_in(trk.err, "tracking", "dropped"), 0) << trk.err;
  EXPECT_EQ(count_in(trk.err, "tracking", "lost"), 0) << trk.err;
  EXPECT_EQ(count_in(trk.err, "tracking", "unaccounted"), 0) << trk.err;
  EXPECT_EQ(count_in(cal.err, "calibration", "dropped"), 0) << cal.err;
  EXPECT_EQ(count_in(cal.err, "calibration", "unaccounted"), 0) << cal.err;

  const auto a = read_angles(live), b = read_angles(offline);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(count_in(trk.err, "tracking", "published"), static_cast<long>(b.size())) << trk.err;
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].joint, b[i].joint);
    ASSERT_DOUBLE_EQ(a[i].t_s, b[i].t_s);
    worst = std::max(worst, std::abs(a[i].theta_deg - b[i].theta_deg));
  }
  // The topics carry readings as float: the angles agree to the CSV's 1e-4°.
  EXPECT_LE(worst, 2e-4);
  // The quality flags agree too: the same pipeline ran.
  const std::string la = read_file(live), lb = read_file(offline);
  auto quality_column = [](const std::string& csv) {
    std::vector<std::string> q;
    std::stringstream ss(csv);
    std::string line;
    std::getline(ss, line);
    while (std::getline(ss, line)) {
      std::stringstream ls(line);
      std::string f;
      for (int i = 0; i < 7 && std::getline(ls, f, ','); ++i) {}
      q.push_back(f);
    }
    return q;
  };
  EXPECT_EQ(quality_column(la), quality_column(lb));

  // Each unit's view of its partner's magnet, against the simulator's truth.
  const auto seen = read_poses(poses), truth = read_poses(e.dir + "/poses_truth.csv");
  EXPECT_EQ(seen.size(), 2 * b.size());
  std::map<std::pair<std::string, long>, Eigen::Vector3d> truth_at;
  for (const auto& p : truth) truth_at[{p.observer, std::lround(p.t_s * 1e6)}] = p.position_mm;
  std::vector<double> err;
  for (const auto& p : seen) {
    const auto it = truth_at.find({p.observer, std::lround(p.t_s * 1e6)});
    if (it != truth_at.end()) err.push_back((p.position_mm - it->second).norm());
  }
  ASSERT_GT(err.size(), seen.size() / 3);  // the distal unit's views fall between its own frame times
  std::nth_element(err.begin(), err.begin() + err.size() / 2, err.end());
  EXPECT_LT(err[err.size() / 2], 3.0) << "median position error, mm";

  // Every service reported on magdot/status.
  const std::string st = read_file(status);
  for (const char* service : {"acquisition,", "calibration,", "tracking,"})
    EXPECT_NE(st.find(std::string("\n") + service), std::string::npos) << service << "\n" << st;
}

// The tracking service's motion filter is replay's: live with `--smooth
// causal`, the angles and their σ are those `magdot replay` gives with the
// same filter and motion noise.
TEST(Services, TheLiveMotionFilterGivesReplaysFilteredAngles) {
  const CalibratedSession& e = elbow();
  const std::string live = e.dir + "/live_causal.csv", offline = e.dir + "/offline_causal.csv";
  const std::vector<std::string> filter = {"--smooth", "causal", "--motion-noise", "2000"};
  std::vector<std::string> args = {"replay", "--rig", e.rig, "--cal", e.cal, "--input", e.session, "--out", offline};
  args.insert(args.end(), filter.begin(), filter.end());
  const RunResult rep = run_magdot(args);
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  EXPECT_NE(rep.out.find("elbow: causal filter, motion noise 2000 deg^2/s^3"), std::string::npos) << rep.out;

  const std::string d = domain();
  Process echo("magdot", {"echo", "magdot/joint_angles", "--domain", d, "--idle", "2", "--timeout", "120", "--out", live});
  std::vector<std::string> targs = {"--rig", e.rig, "--domain", d, "--wait-subscribers", "1", "--reorder-window", "5"};
  targs.insert(targs.end(), filter.begin(), filter.end());
  Process tracking("magdot-tracking", targs);
  Process calibration("magdot-calibration", {"--rig", e.rig, "--cal", e.cal, "--domain", d, "--wait-subscribers", "1"});
  Process acquisition("magdot-acquisition",
                      {"--rig", e.rig, "--input", e.session, "--speed", "0", "--domain", d, "--wait-subscribers", "1"});
  ASSERT_EQ(acquisition.finish().exit_code, 0);
  const RunResult ech = echo.finish();
  ASSERT_EQ(ech.exit_code, 0) << ech.err;
  const RunResult trk = tracking.finish(true);
  ASSERT_EQ(calibration.finish(true).exit_code, 0);
  ASSERT_EQ(trk.exit_code, 0) << trk.err;
  EXPECT_EQ(count_in(trk.err, "tracking", "unaccounted"), 0) << trk.err;

  const auto a = csv_rows(live), b = csv_rows(offline);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(b.size(), 500u);
  double worst_angle = 0, worst_sigma = 0, raw_sigma = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i][1], b[i][1]);
    ASSERT_DOUBLE_EQ(std::stod(a[i][0]), std::stod(b[i][0]));
    worst_angle = std::max(worst_angle, std::abs(std::stod(a[i][2]) - std::stod(b[i][2])));
    worst_sigma = std::max(worst_sigma, std::abs(std::stod(a[i][4]) - std::stod(b[i][4])));
    raw_sigma = std::max(raw_sigma, std::stod(b[i][4]));
  }
  // The topics carry readings as float: the filtered angles agree to the CSV's 1e-4°.
  EXPECT_LE(worst_angle, 2e-4);
  EXPECT_LE(worst_sigma, 2e-4);
  EXPECT_GT(raw_sigma, 0.0);
}

// The acquisition's live source: the simulator run by the service gives the
// frames `magdot simulate` writes, to the topic's float precision.
TEST(Services, LiveSimulationPublishesTheSimulatedSession) {
  const CalibratedSession& e = elbow();
  const std::string d = domain(), raw = e.dir + "/live_raw.csv";
  Process echo("magdot", {"echo", "magdot/raw", "--domain", d, "--idle", "2", "--timeout", "120", "--out", raw});
  const RunResult acq = Process("magdot-acquisition", {"--rig", e.rig, "--scenario", e.scenario, "--speed", "0",
                                                       "--domain", d, "--wait-subscribers", "1"})
                            .finish();
  ASSERT_EQ(acq.exit_code, 0) << acq.err;
  ASSERT_EQ(echo.finish().exit_code, 0);
  // The recorder merges the units' streams back into time order: the file
  // is a raw recording the tools read, row for row the simulated session.
  const RunResult info = run_magdot({"recording", "info", raw});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const auto a = csv_rows(raw), b = csv_rows(e.session);
  ASSERT_EQ(a.size(), b.size());
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i][1], b[i][1]);
    ASSERT_EQ(a[i][2], b[i][2]);
    ASSERT_NEAR(std::stod(a[i][0]), std::stod(b[i][0]), 1e-9);
    for (int c = 3; c < 6; ++c) worst = std::max(worst, std::abs(std::stod(a[i][c]) - std::stod(b[i][c])));
  }
  EXPECT_LT(worst, 1e-3);  // µT: float against the CSV's digits
}

// The README's live demo (scripts/live_demo.sh): the ten-joint body through
// all four services, as fast as they take it and in real time, with two
// CPU-bound processes beside it on this machine. It must finish within
// 3 minutes, every service exit 0 within 5 s of its stop (the script
// checks and fails otherwise), and every frame be accounted for.
class LiveDemoUnderLoad : public ::testing::TestWithParam<const char*> {};

TEST_P(LiveDemoUnderLoad, CarriesTheBodyToTheSkeletonAndAccountsForEveryFrame) {
  const std::string speed = GetParam();
  const std::string out = scratch_dir("live_demo_" + speed);
  ::setenv("MAGDOT_SPEED", speed.c_str(), 1);
  ::setenv("MAGDOT_OUT", out.c_str(), 1);
  ::setenv("MAGDOT_DOMAIN", domain().c_str(), 1);
  const std::string build = std::filesystem::path(MAGDOT_BIN).parent_path().parent_path().string();
  // The load: two busy loops, stopped by their destructors.
  Process burn1("/bin/sh", {"-c", "while :; do :; done"}), burn2("/bin/sh", {"-c", "while :; do :; done"});
  const auto t0 = std::chrono::steady_clock::now();
  const RunResult r = Process("/bin/bash", {source_path("scripts/live_demo.sh"), build}).finish(false, 180);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  burn1.finish(true);
  burn2.finish(true);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_LT(took, 180.0);
  std::printf("live demo at speed %s under load: %.1f s\n", speed.c_str(), took);
  // Every service stopped with exit 0 within 5 s.
  for (const char* service : {"body_model", "tracking", "calibration"})
    EXPECT_NE(r.out.find(std::string("stopped: ") + service + " exit 0 within"), std::string::npos) << service << r.out;
  EXPECT_NE(r.out.find("; unaccounted 0\n"), std::string::npos) << r.out;

  const std::string dir = out + "/live_body_demo";
  const long frames = count_in(read_file(dir + "/acquisition.log"), "acquisition", "published");
  EXPECT_EQ(frames, 20 * 1001);  // twenty units, 20 s at 50 Hz
  const std::string cal = read_file(dir + "/calibration.log");
  EXPECT_EQ(count_in(cal, "calibration", "published"), frames) << cal;
  const std::string trk = read_file(dir + "/tracking.log"), body = read_file(dir + "/body_model.log");
  EXPECT_EQ(count_in(trk, "tracking", "received"), frames) << trk;
  EXPECT_EQ(count_in(trk, "tracking", "dropped"), 0) << trk;
  const long angles = count_in(trk, "tracking", "published");
  EXPECT_EQ(angles, 10 * 1001) << trk;
  EXPECT_EQ(count_in(body, "body_model", "received"), angles) << body;
  EXPECT_EQ(count_in(body, "body_model", "refused"), 0) << body;
  for (const auto* log : {&cal, &trk, &body}) EXPECT_NE(log->find(" unaccounted=0"), std::string::npos) << *log;
  EXPECT_EQ(static_cast<long>(read_angles(dir + "/live_angles.csv").size()), angles);
  // Every skeleton holds the twelve segments of config/rigs/body.yaml.
  std::map<std::string, int> rows_per_stamp;
  std::stringstream ss(read_file(dir + "/skeleton.csv"));
  std::string line;
  std::getline(ss, line);
  while (std::getline(ss, line)) ++rows_per_stamp[line.substr(0, line.find(','))];
  EXPECT_GT(rows_per_stamp.size(), 100u);
  for (const auto& [stamp, rows] : rows_per_stamp) EXPECT_EQ(rows % 12, 0) << stamp;
  EXPECT_NE(r.out.find("live accuracy"), std::string::npos);

  // The hips, placed by `magdot place` (issue 15): RMSE at most 2.5° live,
  // and no row beyond 4σ without a quality flag.
  std::map<std::pair<long long, std::string>, AngleRow> truth;
  for (const AngleRow& t : read_angles(dir + "/truth.csv")) truth[{std::llround(t.t_s * 1e6), t.joint}] = t;
  CsvReader live(dir + "/live_angles.csv");
  const size_t ct = live.require("t_s"), cj = live.require("joint"), cth = live.require("theta_deg"),
               cph = live.require("phi_deg"), cst = live.require("sigma_theta_deg"), csp = live.require("sigma_phi_deg"),
               cq = live.require("quality");
  std::map<std::string, std::pair<double, double>> sum2;
  std::map<std::string, long> n, beyond_unflagged;
  while (live.next()) {
    const std::string joint(live.field(cj));
    if (joint != "hip_l" && joint != "hip_r") continue;
    const auto t = truth.find({std::llround(live.number(ct) * 1e6), joint});
    ASSERT_NE(t, truth.end()) << joint << " at " << live.field(ct);
    const double dth = live.number(cth) - t->second.theta_deg, dph = wrap_deg(live.number(cph) - *t->second.phi_deg);
    sum2[joint].first += dth * dth;
    sum2[joint].second += dph * dph;
    ++n[joint];
    if ((std::abs(dth) > 4 * live.number(cst) || std::abs(dph) > 4 * live.number(csp)) && live.number(cq) == 0)
      ++beyond_unflagged[joint];
  }
  for (const char* hip : {"hip_l", "hip_r"}) {
    ASSERT_EQ(n[hip], 1001) << hip;
    const double rms_theta = std::sqrt(sum2[hip].first / n[hip]), rms_phi = std::sqrt(sum2[hip].second / n[hip]);
    std::printf("%s live: rmse %.3f / %.3f deg, %ld rows beyond 4 sigma unflagged\n", hip, rms_theta, rms_phi,
                beyond_unflagged[hip]);
    EXPECT_LE(rms_theta, 2.5) << hip;
    EXPECT_LE(rms_phi, 2.5) << hip;
    EXPECT_EQ(beyond_unflagged[hip], 0) << hip;
  }
}

INSTANTIATE_TEST_SUITE_P(Speeds, LiveDemoUnderLoad, ::testing::Values("0", "1"),
                         [](const auto& info) { return std::string(info.param) == "0" ? "FullSpeed" : "RealTime"; });

// MAGDOT_DDS_LOG knows one value; a typo is named, not ignored in silence.
TEST(Services, AnUnknownMiddlewareLogLevelIsNamed) {
  const std::string echo = std::string("'") + MAGDOT_BIN + "' echo magdot/status --domain " + domain() + " --timeout 1";
  RunResult r = sh("MAGDOT_DDS_LOG=warnings " + echo, 60);
  EXPECT_NE(r.err.find("MAGDOT_DDS_LOG=warnings ignored: the one value known is \"warning\""), std::string::npos)
      << r.err;
  r = sh("MAGDOT_DDS_LOG=warning " + echo, 60);
  EXPECT_EQ(r.err.find("MAGDOT_DDS_LOG"), std::string::npos) << r.err;
}

// Every thread of a service, the middleware's included, runs under the
// policy of --sched: batch by default (docs/performance.md), normal when
// asked; another name is a usage error.
TEST(Services, RunEveryThreadUnderTheSchedulingPolicyAsked) {
  const CalibratedSession& e = elbow();
  const std::vector<std::pair<std::vector<std::string>, int>> cases = {{{}, SCHED_BATCH},
                                                                       {{"--sched", "normal"}, SCHED_OTHER}};
  for (const auto& [extra, policy] : cases) {
    const std::string d = domain();
    Process echo("magdot", {"echo", "magdot/calibration", "--domain", d, "--timeout", "60", "--out", e.dir + "/sched.csv"});
    std::vector<std::string> args = {"--rig", e.rig, "--cal", e.cal, "--domain", d};
    args.insert(args.end(), extra.begin(), extra.end());
    Process calibration("magdot-calibration", args);
    // Its participant is up, with its threads, once its writer is heard.
    ASSERT_TRUE(echo.wait_for_output("matched a writer of magdot/calibration", 60)) << echo.output();
    std::map<int, int> by_policy;
    for (const auto& t : std::filesystem::directory_iterator("/proc/" + std::to_string(calibration.pid()) + "/task"))
      if (const int p = ::sched_getscheduler(std::stoi(t.path().filename().string())); p >= 0)
        ++by_policy[p];  // -1: a thread that ended since the listing
    EXPECT_GE(by_policy[policy], 3) << "policy " << policy;
    EXPECT_EQ(by_policy.size(), 1u) << "policy " << policy << ": a thread under another";
    EXPECT_EQ(calibration.finish(true, 10).exit_code, 0);
    echo.finish(true, 10);
  }
  const RunResult r = Process("magdot-calibration", {"--rig", e.rig, "--sched", "fifo"}).finish();
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE((r.out + r.err).find("--sched"), std::string::npos) << r.out << r.err;
}

TEST(Services, BadInputIsRefusedInOneLine) {
  const CalibratedSession& e = elbow();
  const std::string other = source_path("config/rigs/knee.yaml");
  // A calibration of the elbow's units against the knee rig.
  RunResult r = Process("magdot-calibration", {"--rig", other, "--cal", e.cal, "--domain", domain()}).finish();
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("units.elbow_"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;

  r = Process("magdot-acquisition", {"--rig", e.rig, "--domain", domain()}).finish();
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("--input"), std::string::npos) << r.err;

  // A session recorded from the knee's units is refused before anything is published.
  r = Process("magdot-acquisition", {"--rig", other, "--input", e.session, "--speed", "0", "--domain", domain()}).finish();
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("session.csv"), std::string::npos) << r.err;

  r = Process("magdot-tracking", {"--rig", e.rig, "--method", "magic", "--domain", domain()}).finish();
  EXPECT_NE(r.exit_code, 0);
  for (const char* service : {"magdot-acquisition", "magdot-calibration", "magdot-tracking"}) {
    r = Process(service, {"--help"}).finish();
    EXPECT_EQ(r.exit_code, 0) << service;
    EXPECT_NE(r.out.find("--domain"), std::string::npos) << service;
  }
}

}  // namespace
}  // namespace magdot::test
