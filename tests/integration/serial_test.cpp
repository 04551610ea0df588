// Units on serial lines, end to end: two emulated units (the firmware's core
// over the register model of their sensors, fed by the simulator) on two
// ptys → acquisition (--serial) → calibration → tracking → magdot echo, as
// real processes. The angles must be the ones `magdot replay` finds in the
// same simulated motion, with the units' clocks 200 ppm apart, and a line
// that flips bits must lose only the frames it hit, each counted.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <regex>

#include "common/results_csv.h"
#include "support/test_support.h"

namespace magdot::test {
namespace {

std::string domain() { return std::to_string(10 + ::getpid() % 80); }

struct Comparison {
  size_t matched = 0, rows = 0;
  double worst_deg = 0, rms_deg = 0;
  double worst_at_s = 0;
  size_t beyond_0_05 = 0;
};
// Live rows against the replay's, each matched to the replay's row of its
// joint nearest in time (within 5 ms: the serial path's times are the
// units' clocks mapped onto one, not the recording's numbers).
Comparison compare_nearest(const std::string& live_csv, const std::string& replay_csv) {
  std::map<std::string, std::map<double, double>> replay;
  for (const auto& r : read_angles(replay_csv)) replay[r.joint][r.t_s] = r.theta_deg;
  Comparison c;
  double sum2 = 0;
  for (const auto& r : read_angles(live_csv)) {
    ++c.rows;
    const auto& rows = replay[r.joint];
    auto it = rows.lower_bound(r.t_s);
    double best = 1e9, theta = 0;
    for (auto k : {it, it == rows.begin() ? it : std::prev(it)})
      if (k != rows.end() && std::abs(k->first - r.t_s) < best) best = std::abs(k->first - r.t_s), theta = k->second;
    if (best > 0.005) continue;
    ++c.matched;
    const double d = std::abs(r.theta_deg - theta);
    if (d > c.worst_deg) c.worst_deg = d, c.worst_at_s = r.t_s;
    c.beyond_0_05 += d > 0.05;
    sum2 += d * d;
  }
  c.rms_deg = c.matched ? std::sqrt(sum2 / c.matched) : 0;
  return c;
}

struct SerialRun {
  RunResult units, acquisition, calibration, tracking, echo;
};

// A count of one unit's line in the emulator's summary.
long unit_field(const RunResult& units, const std::string& unit, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(units.err, m, std::regex(unit + ":.* " + key + "=([0-9]+)"))) return -1;
  return std::stol(m[1]);
}
long both(const RunResult& units, const std::string& key) {
  return unit_field(units, "elbow_p", key) + unit_field(units, "elbow_d", key);
}

// The chain on one host; `extra` goes to both emulators.
SerialRun run_serial(const CalibratedSession& e, const std::string& speed, double distal_drift_ppm,
                     const std::vector<std::string>& extra, const std::string& out) {
  const std::string d = domain();
  // Both units in one emulator: one world, paced by one clock.
  std::vector<std::string> args{"--rig", e.rig, "--scenario", e.scenario, "--unit", "elbow_p", "--unit", "elbow_d",
                                "--pty", "--speed", speed, "--drift-ppm", "0", "--drift-ppm",
                                std::to_string(distal_drift_ppm)};
  args.insert(args.end(), extra.begin(), extra.end());
  Process units("magdot-device-sim", args);
  EXPECT_TRUE(units.wait_for_output("elbow_d (hardware id 2) on /dev/pts/", 60)) << units.output();
  std::vector<std::string> ptys;
  const std::string o = units.output();
  const std::regex pts("/dev/pts/[0-9]+");
  for (std::sregex_iterator it(o.begin(), o.end(), pts), end; it != end; ++it)
    ptys.push_back(it->str());
  EXPECT_EQ(ptys.size(), 2u) << o;
  ptys.resize(2, "(no pty)");
  const std::string p_pty = ptys[0], d_pty = ptys[1];
  Process echo("magdot", {"echo", "magdot/joint_angles", "--domain", d, "--idle", "3", "--timeout", "600", "--out", out});
  Process tracking("magdot-tracking", {"--rig", e.rig, "--domain", d, "--wait-subscribers", "1"});
  Process calibration("magdot-calibration", {"--rig", e.rig, "--cal", e.cal, "--domain", d, "--wait-subscribers", "1"});
  Process acquisition("magdot-acquisition", {"--rig", e.rig, "--serial", p_pty, "--serial", d_pty, "--domain", d,
                                             "--wait-subscribers", "1"});
  SerialRun r;
  // The units end their session, the lines close, acquisition ends.
  r.acquisition = acquisition.finish(false, 600);
  r.units = units.finish(true, 60);
  r.echo = echo.finish(false, 120);
  r.tracking = tracking.finish(true);
  r.calibration = calibration.finish(true);
  return r;
}

void expect_clean(const SerialRun& r, bool every_frame_paired = true) {
  EXPECT_EQ(r.acquisition.exit_code, 0) << r.acquisition.err;
  EXPECT_EQ(r.calibration.exit_code, 0) << r.calibration.err;
  EXPECT_EQ(r.tracking.exit_code, 0) << r.tracking.err;
  EXPECT_EQ(r.echo.exit_code, 0) << r.echo.err;
  EXPECT_EQ(count_in(r.acquisition.err, "acquisition", "unaccounted"), 0) << r.acquisition.err;
  if (every_frame_paired) {
    EXPECT_EQ(count_in(r.tracking.err, "tracking", "lost.unpaired"), 0) << r.tracking.err;
  }
  EXPECT_EQ(count_in(r.tracking.err, "tracking", "unaccounted"), 0) << r.tracking.err;
}

TEST(SerialUnits, TwoEmulatedUnitsGiveTheReplaysElbowAngles) {
  const CalibratedSession e = elbow_sweep("serial_elbow", 21, 6, 2);
  const std::string live = e.dir + "/live.csv";
  const SerialRun r = run_serial(e, "4", 200, {}, live);
  expect_clean(r);
  const long sent = both(r.units, "sent");
  EXPECT_GT(sent, 1000);
  EXPECT_EQ(count_in(r.acquisition.err, "acquisition", "published"), sent) << r.acquisition.err;
  EXPECT_EQ(count_in(r.acquisition.err, "acquisition", "lost"), 0) << r.acquisition.err;
  EXPECT_NE(r.acquisition.err.find("elbow_d's clock runs +"), std::string::npos) << r.acquisition.err;

  const Comparison c = compare_nearest(live, e.replay);
  EXPECT_EQ(c.rows, read_angles(e.replay).size());
  EXPECT_EQ(c.matched, c.rows);
  // The serial path quantises temperature to the chip's 1/45.2 °C; nothing
  // else differs from the recording: far below the noise (σ ≈ 0.1–0.3°).
  EXPECT_LT(c.worst_deg, 0.05) << "worst |live − replay|, degrees";
  std::printf("serial vs replay: %zu rows, worst %.4f°, rms %.5f°\n", c.matched, c.worst_deg, c.rms_deg);
}

TEST(SerialUnits, TwoHundredPpmApartTheUnitsStayPairedForTenMinutes) {
  const CalibratedSession e = simulate_and_calibrate(
      "serial_drift", "config/rigs/elbow.yaml",
      "seed: 23\nrate_hz: 16\nmotions: {elbow: [{sweep: {from_deg: 0, to_deg: 120, period_s: 10, cycles: 60}}]}\n"
      "calibration: {bias_s: 5, thermal_s: 120, iron_s: 60}\n");
  const std::string live = e.dir + "/live.csv";
  // Ten minutes at 20× their clocks: 30 s here; the proximal unit 100 ppm
  // slow, the distal 100 ppm fast.
  const SerialRun r = run_serial(e, "20", 200, {}, live);
  expect_clean(r);
  EXPECT_EQ(count_in(r.acquisition.err, "acquisition", "lost"), 0) << r.acquisition.err;
  const Comparison c = compare_nearest(live, e.replay);
  EXPECT_EQ(c.matched, read_angles(e.replay).size());
  // A frame paired one period off moves the angle by up to 1.5° here (the
  // sweep runs at 24°/s): every row agrees far closer than that.
  EXPECT_LT(c.worst_deg, 0.05) << "worst |live − replay|, degrees";
  std::printf("10 min, 200 ppm: %zu rows, worst %.4f° at %.3f s, %zu beyond 0.05°, rms %.5f°\n", c.matched,
              c.worst_deg, c.worst_at_s, c.beyond_0_05, c.rms_deg);
}

TEST(SerialUnits, ACorruptLineLosesOnlyTheFramesItHitEachCounted) {
  const CalibratedSession e = elbow_sweep("serial_corrupt", 22, 6, 2);
  const std::string live = e.dir + "/live.csv";
  const SerialRun r = run_serial(e, "4", 0, {"--corrupt", "1e-4", "--seed", "5"}, live);
  expect_clean(r, false);  // a proximal frame whose partner was hit is unpaired, and counted
  const long sent = both(r.units, "sent");
  const long hit = both(r.units, "corrupted_frames");
  ASSERT_GT(hit, 3) << r.units.err;
  const std::string& a = r.acquisition.err;
  const long published = count_in(a, "acquisition", "published"), lost = count_in(a, "acquisition", "lost.link");
  // Every frame sent is published or counted lost, and only those hit are
  // lost (a flipped delimiter merges a frame with its neighbour).
  EXPECT_EQ(published + lost, sent) << a;
  EXPECT_GE(lost, hit) << a;
  EXPECT_LE(lost, hit + 2) << a;
  EXPECT_GE(count_in(a, "acquisition", "link.crc_errors") + count_in(a, "acquisition", "link.malformed"), hit - 2) << a;
  std::printf("1e-4 of bytes flipped: %ld frames sent, %ld hit, %ld lost, %ld published\n", sent, hit, lost, published);
  // The frames that came give the replay's angles.
  const Comparison c = compare_nearest(live, e.replay);
  EXPECT_EQ(c.matched, c.rows);
  EXPECT_LT(c.worst_deg, 0.05);
}

}  // namespace
}  // namespace magdot::test

namespace magdot::test {
namespace {

// `magdot record` from two emulated units, one of whose sensors resets by
// itself (configured anew within the frame: nothing lost) while another
// unit's sensor stops answering (each frame after refused, by name).
TEST(SerialUnits, RecordWritesTheSessionAndCountsASensorThatFails) {
  const CalibratedSession e = elbow_sweep("serial_record", 24, 6, 2);
  Process units("magdot-device-sim", {"--rig", e.rig, "--scenario", e.scenario, "--unit", "elbow_p", "--unit",
                                      "elbow_d", "--pty", "--speed", "8", "--fault", "elbow_p/reset:2@5",
                                      "--fault", "elbow_d/no-answer:3@10"});
  ASSERT_TRUE(units.wait_for_output("elbow_d (hardware id 2) on /dev/pts/", 60)) << units.output();
  std::vector<std::string> ptys;
  const std::string o = units.output();
  const std::regex pts("/dev/pts/[0-9]+");
  for (std::sregex_iterator it(o.begin(), o.end(), pts), end; it != end; ++it) ptys.push_back(it->str());
  ASSERT_EQ(ptys.size(), 2u);
  const std::string out = e.dir + "/recorded.csv";
  const RunResult rec = run_magdot({"record", "--rig", e.rig, "--serial", ptys[0], "--serial", ptys[1], "--out", out});
  const RunResult u = units.finish(true, 60);
  ASSERT_EQ(rec.exit_code, 0) << rec.err;
  EXPECT_NE(rec.err.find("magdot record: "), std::string::npos) << rec.err;  // the progress line
  EXPECT_EQ(unit_field(u, "elbow_p", "reinitialisations"), 1) << u.err;

  // Every row of the simulated session, to the recording's precision, but
  // the distal unit's frames from 10 s on, refused.
  std::map<std::pair<std::string, long>, std::vector<std::string>> session;
  for (const auto& r : csv_rows(e.session)) session[{r[1] + "/" + r[2], std::lround(std::stod(r[0]) * 50)}] = r;
  long rows = 0, worst_t_us = 0;
  double worst_b = 0, worst_temp = 0;
  for (const auto& r : csv_rows(out)) {
    ++rows;
    const auto it = session.find({r[1] + "/" + r[2], std::lround(std::stod(r[0]) * 50)});
    ASSERT_NE(it, session.end()) << r[0] << " " << r[1];
    worst_t_us = std::max(worst_t_us, std::lround(std::abs(std::stod(r[0]) - std::stod(it->second[0])) * 1e6));
    for (int k = 3; k < 6; ++k) worst_b = std::max(worst_b, std::abs(std::stod(r[k]) - std::stod(it->second[k])));
    worst_temp = std::max(worst_temp, std::abs(std::stod(r[6]) - std::stod(it->second[6])));
  }
  long distal_after = 0;
  for (const auto& [key, r] : session)
    if (r[1] == "elbow_d" && std::stod(r[0]) >= 10.0) ++distal_after;
  EXPECT_EQ(rows, static_cast<long>(session.size()) - distal_after);
  EXPECT_LE(worst_b, 0.0011) << "µT";
  EXPECT_LE(worst_temp, 0.0121) << "°C: the chip's 1/45.2 °C";
  EXPECT_LE(worst_t_us, 5000) << "µs: the distal unit's clock mapped onto the proximal's";
  EXPECT_EQ(count_in(rec.err, "record", "refused.sensor fault") * 10, distal_after) << rec.err;
  EXPECT_NE(rec.err.find("sensor 3 status 0xFF"), std::string::npos) << rec.err;
  EXPECT_EQ(count_in(rec.err, "record", "unaccounted"), 0) << rec.err;
}

}  // namespace
}  // namespace magdot::test
