// Interoperability with an independent DDS implementation: a Cyclone DDS
// participant (tests/interop/cyclone_peer.c, types from Cyclone's own idlc)
// reads the live services' joint angles and skeleton, and injects good and
// bad frames that the services must take, or refuse and count.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <tuple>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include "common/results_csv.h"
#include "common/rig.h"
#include "dds/node.h"
#include "magdot_idl/magdotPubSubTypes.h"
#include "support/test_support.h"

namespace magdot::test {
namespace {

std::string domain() { return std::to_string(20 + ::getpid() % 30); }

// A short elbow session, calibrated like the main job, and its replay.
const CalibratedSession& elbow() {
  static const CalibratedSession e = elbow_sweep("interop", 5, 6, 1);
  return e;
}

void expect_same_angles(const std::string& got_path, const std::string& want_path) {
  auto got = read_angles(got_path), want = read_angles(want_path);
  // Readers may take the joints' streams interleaved differently.
  auto by_time = [](const auto& a, const auto& b) { return std::tie(a.t_s, a.joint) < std::tie(b.t_s, b.joint); };
  std::sort(got.begin(), got.end(), by_time);
  std::sort(want.begin(), want.end(), by_time);
  ASSERT_EQ(got.size(), want.size());
  ASSERT_GT(want.size(), 100u);
  double worst = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].joint, want[i].joint) << i;
    ASSERT_NEAR(got[i].t_s, want[i].t_s, 1e-6) << i;
    worst = std::max(worst, std::abs(got[i].theta_deg - want[i].theta_deg));
    ASSERT_EQ(got[i].phi_deg.has_value(), want[i].phi_deg.has_value()) << i;
    if (want[i].phi_deg) worst = std::max(worst, std::abs(*got[i].phi_deg - *want[i].phi_deg));
  }
  // The topics carry readings as float: the angles agree to the CSV's 1e-4°.
  EXPECT_LE(worst, 2e-4);
}

class Cyclone : public ::testing::Test {
 protected:
  void SetUp() override {
    // Cyclone on this host only: loopback, with its peers found by unicast
    // (the Fast DDS side keeps to loopback too: support/fastdds_loopback.xml).
    ::setenv("CYCLONEDDS_URI", kCycloneLoopback, 1);
    ASSERT_NE(std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE"), nullptr) << "run by ctest, with the loopback profile";
  }
};

// Joint angles read by Cyclone from the live services equal `magdot replay`.
TEST_F(Cyclone, ReadsTheLiveJointAnglesAsReplayGivesThem) {
  const CalibratedSession& e = elbow();
  const std::string d = domain(), got = e.dir + "/cyclone_angles.csv", want = e.replay;
  ::setenv("MAGDOT_DOMAIN", d.c_str(), 1);
  Process peer(MAGDOT_CYCLONE_PEER, {"angles", got, "3", "120"});
  Process tracking("magdot-tracking", {"--rig", e.rig, "--wait-subscribers", "1", "--reorder-window", "5"});
  // Tracking sees the Cyclone reader before that reader has matched it: the
  // stream starts only once the peer says it has.
  ASSERT_TRUE(peer.wait_for_output("matched", 60));
  Process calibration("magdot-calibration", {"--rig", e.rig, "--cal", e.cal, "--wait-subscribers", "1"});
  const RunResult acq =
      Process("magdot-acquisition", {"--rig", e.rig, "--input", e.session, "--speed", "0", "--wait-subscribers", "1"})
          .finish(false, 120);
  ASSERT_EQ(acq.exit_code, 0) << acq.err;
  const RunResult p = peer.finish(false, 150);
  ASSERT_EQ(p.exit_code, 0) << p.err;
  EXPECT_EQ(tracking.finish(true, 30).exit_code, 0);
  EXPECT_EQ(calibration.finish(true, 30).exit_code, 0);
  expect_same_angles(got, want);
}

// The skeleton and angles of the live body demo, read by Cyclone, equal
// what the project's own recorders wrote.
TEST_F(Cyclone, ReadsTheLiveSkeletonAsTheRecorderWritesIt) {
  const std::string d = domain(), out = scratch_dir("interop_body");
  ::setenv("MAGDOT_DOMAIN", d.c_str(), 1);
  ::setenv("MAGDOT_SPEED", "0", 1);
  ::setenv("MAGDOT_OUT", out.c_str(), 1);
  ::setenv("MAGDOT_EXTRA_READERS", "1", 1);  // the services wait for the Cyclone readers too
  const std::string skeleton = out + "/cyclone_skeleton.csv", angles = out + "/cyclone_angles.csv";
  Process skel(MAGDOT_CYCLONE_PEER, {"skeleton", skeleton, "4", "170"});
  Process ang(MAGDOT_CYCLONE_PEER, {"angles", angles, "4", "170"});
  const std::string build = std::filesystem::path(MAGDOT_BIN).parent_path().parent_path().string();
  const RunResult demo = Process("/bin/bash", {source_path("scripts/live_demo.sh"), build}).finish(false, 180);
  ::unsetenv("MAGDOT_EXTRA_READERS");
  ASSERT_EQ(demo.exit_code, 0) << demo.out << demo.err;
  ASSERT_EQ(skel.finish(false, 60).exit_code, 0);
  ASSERT_EQ(ang.finish(false, 60).exit_code, 0);
  const std::string dir = out + "/live_body_demo";
  expect_same_angles(angles, dir + "/live_angles.csv");
  const auto got = csv_rows(skeleton), want = csv_rows(dir + "/skeleton.csv");
  ASSERT_EQ(got.size(), want.size());
  ASSERT_GT(want.size(), 12u * 100);
  for (size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].size(), 10u);
    EXPECT_EQ(got[i][1], want[i][1]);
    ASSERT_EQ(got[i][2], want[i][2]) << i;
    for (int c : {0, 3, 4, 5, 6, 7, 8, 9}) ASSERT_NEAR(std::stod(got[i][c]), std::stod(want[i][c]), 2e-3) << i << "," << c;
  }
}

// Frames injected through Cyclone: the bad-frame matrix first, then the
// recording's frames, then a 10 s flood of a unit no rig has. Calibration
// refuses and counts each bad one under its field, stays up, and the
// angles of the good frames are those `magdot replay` gives.
TEST_F(Cyclone, InjectedBadFramesAreRefusedAndCountedAndTheAnglesStayRight) {
  const CalibratedSession& e = elbow();
  const std::string d = domain(), got = e.dir + "/injected_angles.csv", want = e.replay;
  ::setenv("MAGDOT_DOMAIN", d.c_str(), 1);
  Process echo("magdot", {"echo", "magdot/joint_angles", "--idle", "3", "--timeout", "170", "--out", got});
  Process tracking("magdot-tracking", {"--rig", e.rig, "--wait-subscribers", "1", "--reorder-window", "5"});
  Process calibration("magdot-calibration", {"--rig", e.rig, "--cal", e.cal, "--wait-subscribers", "1"});
  // Frames beyond the IDL's bounds first, from unbounded types.
  const std::string unit = load_rig(e.rig).units.front().id;
  const RunResult big = Process(MAGDOT_CYCLONE_OVERSIZE, {unit}).finish(false, 60);
  ASSERT_EQ(big.exit_code, 0) << big.err;
  ASSERT_NE(big.out.find("oversize: 3 frames"), std::string::npos) << big.out;
  // Calibration's status: each frame it handled, or dropped, is received.
  dds::Node node("test-interop", std::stoi(d));
  dds::Reader<msg::StatusPubSubType> status(node, dds::kStatusTopic, dds::Durability::kLatched);
  const RunResult inj = Process(MAGDOT_CYCLONE_PEER, {"inject", e.session, "10"}).finish(false, 150);
  ASSERT_EQ(inj.exit_code, 0) << inj.err;
  // "injected: 8 bad, N frames, M flood"
  long frames = 0, flood = 0;
  ASSERT_EQ(std::sscanf(inj.out.c_str(), "injected: 8 bad, %ld frames, %ld flood", &frames, &flood), 2) << inj.out;
  // The flood is acknowledged once it is in calibration's queue: it is
  // stopped only when it has handled everything (a stop would drop what is
  // left, counted, and no refusal could be checked).
  const auto drained_by = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  for (unsigned long long handled = 0;
       handled < static_cast<unsigned long long>(8 + frames + flood) && std::chrono::steady_clock::now() < drained_by;)
    if (const auto st = status.pop(std::chrono::milliseconds(500)); st && st->service() == "calibration")
      handled = st->received();
  const RunResult ech = echo.finish(false, 180);
  ASSERT_EQ(ech.exit_code, 0) << ech.err;
  const RunResult trk = tracking.finish(true, 30), cal = calibration.finish(true, 30);
  ASSERT_EQ(cal.exit_code, 0) << cal.err;
  ASSERT_EQ(trk.exit_code, 0) << trk.err;
  std::printf("%s%s", inj.out.c_str(), cal.err.substr(cal.err.rfind("calibration: received=")).c_str());
  EXPECT_GT(flood, 1000);
  EXPECT_EQ(count_in(cal.err, "calibration", "received"), 8 + frames + flood) << cal.err;
  EXPECT_EQ(count_in(cal.err, "calibration", "published"), frames) << cal.err;
  EXPECT_EQ(count_in(cal.err, "calibration", "refused.readings"), 3) << cal.err;  // NaN, 1 of 10, none
  EXPECT_EQ(count_in(cal.err, "calibration", "refused.sensor"), 2) << cal.err;    // out of range, repeated
  EXPECT_EQ(count_in(cal.err, "calibration", "refused.seq"), 2) << cal.err;       // 1e9 jump, near 2^64
  EXPECT_EQ(count_in(cal.err, "calibration", "refused.unit"), 1 + flood) << cal.err;
  // Beyond the IDL's bounds: a 4,096-character unit id, 1,000 and 33
  // readings. The middleware drops them before calibration sees them, and
  // calibration counts them from its log.
  EXPECT_EQ(count_in(cal.err, "calibration", "lost.oversize"), 3) << cal.err;
  EXPECT_EQ(count_in(cal.err, "calibration", "lost"), 3) << cal.err;
  EXPECT_EQ(count_in(cal.err, "calibration", "unaccounted"), 0) << cal.err;
  EXPECT_EQ(count_in(trk.err, "tracking", "received"), frames) << trk.err;
  EXPECT_EQ(count_in(trk.err, "tracking", "lost"), 0) << trk.err;
  expect_same_angles(got, want);
}

}  // namespace
}  // namespace magdot::test
