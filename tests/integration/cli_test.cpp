// The magdot executable as a user runs it: exit codes, one-line errors, and
// flat memory on a long recording.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "common/csv.h"
#include "support/test_support.h"

namespace magdot {
namespace {

using test::run_magdot;

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(Cli, HelpOnEveryVerb) {
  for (auto args : std::vector<std::vector<std::string>>{
           {"--help"}, {"rig", "--help"}, {"rig", "check", "--help"},
           {"recording", "--help"}, {"recording", "info", "--help"},
           {"simulate", "--help"}, {"crlb", "--help"}, {"calibrate", "--help"},
           {"calibrate", "thermal", "--help"}, {"calibrate", "bias", "--help"}, {"calibrate", "iron", "--help"},
           {"calibrate", "skin", "--help"}, {"calibrate", "show", "--help"}, {"localize", "--help"},
           {"replay", "--help"}, {"eval", "--help"}}) {
    auto r = run_magdot(args);
    EXPECT_EQ(r.exit_code, 0) << args.back();
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << r.out;
  }
}

TEST(Cli, NoVerbOrUnknownVerbFails) {
  EXPECT_NE(run_magdot({}).exit_code, 0);
  EXPECT_NE(run_magdot({"frobnicate"}).exit_code, 0);
}

TEST(Cli, RigCheckSummarisesShippedRigs) {
  auto r = run_magdot({"rig", "check", test::source_path("config/rigs/elbow.yaml")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("OK, 2 unit(s), 1 joint(s)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("elbow_d"), std::string::npos);
  r = run_magdot({"rig", "check", test::source_path("config/rigs/shoulder.yaml")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("(0.00, 0.00, 1.00)"), std::string::npos) << r.out;
}

TEST(Cli, BadRigIsOneLineAndNonZero) {
  const std::string dir = test::scratch_dir("cli_bad");
  test::write_file(dir + "/r.yaml",
                   "units:\n  - id: a\n    sensors_mm: [[0,0,0]]\n    magnet: {position_mm: [0,0,0], "
                   "moment_dir: [0,0,1], moment_Am2: 0}\n");
  auto r = run_magdot({"rig", "check", dir + "/r.yaml"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("r.yaml:4: units[a].magnet.moment_Am2: must be > 0"), std::string::npos) << r.err;
}

TEST(Cli, RecordingInfoOnBadFileNamesTheLine) {
  const std::string dir = test::scratch_dir("cli_rec");
  test::write_file(dir + "/s.csv", "t_s,unit,sensor,bx_uT,by_uT,bz_uT,temp_C\n0,a,0,1,2,3,30\n0,a,1,1,2\n");
  auto r = run_magdot({"recording", "info", dir + "/s.csv"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(lines(r.err), 1);
  EXPECT_NE(r.err.find("s.csv:3: expected 7 fields, found 5"), std::string::npos) << r.err;
  r = run_magdot({"recording", "info", dir + "/missing.csv"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("missing.csv: cannot open"), std::string::npos) << r.err;
}

TEST(Cli, SimulateThenCrlb) {
  const std::string dir = test::scratch_dir("cli_sim");
  test::write_file(dir + "/s.yaml", "seed: 2\nmotions: {elbow: [{sweep: {from_deg: 0, to_deg: 90, period_s: 4}}]}\n"
                                    "calibration: {bias_s: 1, thermal_s: 2}\n");
  const std::string rig = test::source_path("config/rigs/elbow.yaml");
  auto r = run_magdot({"simulate", "--rig", rig, "--scenario", dir + "/s.yaml", "--out", dir + "/out"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"session.csv", "truth.csv", "poses_truth.csv", "bias.csv", "thermal.csv"})
    EXPECT_FALSE(test::read_file(dir + "/out/" + f).empty()) << f;
  r = run_magdot({"crlb", "--rig", rig, "--scenario", dir + "/s.yaml", "--out", dir + "/crlb.csv"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("elbow"), std::string::npos) << r.out;
  EXPECT_NE(test::read_file(dir + "/crlb.csv").find("t_s,joint,sigma_theta_deg,sigma_phi_deg"), std::string::npos);
  // --skip: the summary over the frames from 2 s, as the per-frame file has them.
  std::istringstream rows(test::read_file(dir + "/crlb.csv"));
  std::string row;
  std::getline(rows, row);
  long from_2s = 0, all = 0;
  double sum2 = 0;
  while (std::getline(rows, row)) {
    ++all;
    std::istringstream fields(row);  // t_s,joint,sigma_theta_deg,(blank: a hinge)
    std::string t_s, id, sigma_s;
    std::getline(fields, t_s, ',');
    std::getline(fields, id, ',');
    std::getline(fields, sigma_s, ',');
    const double t = std::stod(t_s), sigma = std::stod(sigma_s);
    if (t >= 2.0) ++from_2s, sum2 += sigma * sigma;
  }
  r = run_magdot({"crlb", "--rig", rig, "--scenario", dir + "/s.yaml", "--skip", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream summary(r.out.substr(r.out.find('\n') + 1));
  std::string joint;
  long frames = 0;
  double rms = 0;
  summary >> joint >> frames >> rms;
  EXPECT_GT(all, from_2s);
  EXPECT_EQ(frames, from_2s) << r.out;
  EXPECT_NEAR(rms, std::sqrt(sum2 / static_cast<double>(from_2s)), 1e-3) << r.out;
  // A scenario naming a joint the rig lacks is one line, naming the key.
  test::write_file(dir + "/bad.yaml", "motions: {knee: [{hold: {theta_deg: 1, duration_s: 1}}]}\n");
  r = run_magdot({"simulate", "--rig", rig, "--scenario", dir + "/bad.yaml", "--out", dir + "/o2"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("bad.yaml:1: motions.knee: unknown joint 'knee'"), std::string::npos) << r.err;
}

// The whole offline chain as a user types it, then each kind of bad input.
TEST(Cli, CalibrateLocalizeReplayEval) {
  const std::string dir = test::scratch_dir("cli_chain");
  const std::string rig = test::source_path("config/rigs/elbow.yaml");
  test::write_file(dir + "/s.yaml", "seed: 4\nmotions: {elbow: [{hold: {theta_deg: 0, duration_s: 3}}, "
                                    "{hold: {theta_deg: 80, duration_s: 4, ramp_s: 1}}, "
                                    "{sweep: {from_deg: 0, to_deg: 100, period_s: 5}}]}\n"
                                    "calibration: {bias_s: 5, thermal_s: 120, iron_s: 60}\n");
  ASSERT_EQ(run_magdot({"simulate", "--rig", rig, "--scenario", dir + "/s.yaml", "--out", dir}).exit_code, 0);
  const std::string cal = dir + "/cal.yaml", ses = dir + "/session.csv";
  auto ok = [](const test::RunResult& r) {
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r;
  };
  ok(run_magdot({"calibrate", "thermal", "--rig", rig, "--input", dir + "/thermal.csv", "--out", cal}));
  ok(run_magdot({"calibrate", "iron", "--rig", rig, "--input", dir + "/iron.csv", "--cal", cal, "--out", cal}));
  ok(run_magdot({"calibrate", "bias", "--rig", rig, "--input", dir + "/bias.csv", "--cal", cal, "--out", cal}));
  ok(run_magdot({"calibrate", "skin", "--rig", rig, "--cal", cal, "--input", ses, "--joint", "elbow", "--zero", "0.5:2.5",
                 "--landmark", "4.5:6.5:80", "--out", cal}));
  const auto show = ok(run_magdot({"calibrate", "show", cal}));
  for (const char* what : {"thermal", "bias", "iron", "skin"}) EXPECT_NE(show.out.find(what), std::string::npos) << show.out;
  ok(run_magdot({"localize", "--rig", rig, "--cal", cal, "--input", ses, "--out", dir + "/poses.csv"}));
  EXPECT_NE(test::read_file(dir + "/poses.csv").find("t_s,observer,target,x_mm,y_mm,z_mm,mx,my,mz"), std::string::npos);
  for (const char* method : {"joint", "paper"}) {
    ok(run_magdot({"replay", "--method", method, "--rig", rig, "--cal", cal, "--input", ses, "--out", dir + "/a.csv"}));
    EXPECT_EQ(test::read_file(dir + "/a.csv").rfind("t_s,joint,theta_deg,phi_deg,", 0), 0u);
    const auto ev = ok(run_magdot({"eval", "--truth", dir + "/truth.csv", "--angles", dir + "/a.csv"}));
    EXPECT_NE(ev.out.find("100.0%"), std::string::npos) << ev.out;
  }

  // The paper's free moment: the magnet's strength is fitted too.
  ok(run_magdot({"localize", "--moment", "free", "--rig", rig, "--cal", cal, "--input", ses, "--out", dir + "/pf.csv"}));
  {
    CsvReader in(dir + "/pf.csv");
    const size_t m = in.require("moment_Am2");
    ASSERT_TRUE(in.next());
    EXPECT_NE(in.number(m), 0.2);  // fitted, not the rig's value
    EXPECT_NEAR(in.number(m), 0.2, 0.1);
  }

  auto bad = [](const test::RunResult& r, const std::string& expected) {
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
  };
  const std::string shoulder = test::source_path("config/rigs/shoulder.yaml");
  // Rig and calibration do not match.
  bad(run_magdot({"replay", "--rig", shoulder, "--cal", cal, "--input", ses, "--out", dir + "/x.csv"}),
      "units.elbow_d: unit not in the rig");
  // The recording's units are not in the rig.
  bad(run_magdot({"replay", "--rig", shoulder, "--input", ses, "--out", dir + "/x.csv"}),
      "session.csv:2: unit: unit 'elbow_p' is not in the rig");
  // A unit of the recording that the calibration lacks.
  test::write_file(dir + "/partial.yaml", "magdot_calibration: 1\nunits:\n  elbow_p: {}\n");
  bad(run_magdot({"replay", "--rig", rig, "--cal", dir + "/partial.yaml", "--input", ses, "--out", dir + "/x.csv"}),
      "units.elbow_d: the recording's unit 'elbow_d' is not calibrated");
  bad(run_magdot({"calibrate", "show", dir + "/s.yaml"}), "s.yaml:1: magdot_calibration: missing");
  bad(run_magdot({"calibrate", "skin", "--rig", rig, "--cal", cal, "--input", ses, "--joint", "elbow", "--zero", "2:1",
                  "--landmark", "4.5:6.5:80", "--out", dir + "/y.yaml"}),
      "--zero: the window must end after it starts");
  bad(run_magdot({"calibrate", "thermal", "--rig", rig, "--input", dir + "/bias.csv", "--out", dir + "/y.yaml"}),
      "needs 3.0 °C or more");
  bad(run_magdot({"eval", "--truth", dir + "/truth.csv", "--angles", dir + "/poses.csv"}),
      "poses.csv:1: header has no column 'joint'");
  EXPECT_NE(run_magdot({"replay", "--method", "magic", "--rig", rig, "--input", ses, "--out", dir + "/x.csv"}).exit_code, 0);
}

// Issue 4: replay holds no more memory for a recording 37 times longer.
TEST(Cli, ReplayMemoryStaysFlatWithLength) {
  // AddressSanitizer keeps freed memory in quarantine (256 MB): resident
  // memory is then the sanitizer's, and the Release build measures ours.
  if (test::kSanitizedBuild) GTEST_SKIP() << "memory is measured in the build without sanitizers";
  const std::string dir = test::scratch_dir("cli_replay_mem");
  const std::string rig = test::source_path("config/rigs/elbow.yaml");
  long rss[2];
  const char* cycles[2] = {"1", "37"};
  for (int i = 0; i < 2; ++i) {
    const std::string d = dir + "/" + std::to_string(i);
    test::write_file(dir + "/s.yaml", std::string("seed: 3\nrate_hz: 100\nmotions: {elbow: [{sweep: {from_deg: 0, "
                                                  "to_deg: 120, period_s: 8, cycles: ") +
                                          cycles[i] + "}}]}\ncalibration: {bias_s: 2, thermal_s: 1, iron_s: 1}\n");
    ASSERT_EQ(run_magdot({"simulate", "--rig", rig, "--scenario", dir + "/s.yaml", "--out", d}).exit_code, 0);
    ASSERT_EQ(run_magdot({"calibrate", "bias", "--rig", rig, "--input", d + "/bias.csv", "--out", d + "/c.yaml"}).exit_code, 0);
    const auto r =
        run_magdot({"replay", "--rig", rig, "--cal", d + "/c.yaml", "--input", d + "/session.csv", "--out", d + "/a.csv"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    rss[i] = r.peak_rss_kb;
  }
  std::printf("replay peak RSS: %ld kB (8 s), %ld kB (296 s)\n", rss[0], rss[1]);
  EXPECT_LT(rss[1], rss[0] + 2048);
}

// Issue 16: the joints tracked on several threads give the very bytes one
// thread gives, with and without the motion filter; a bad count is refused.
TEST(Cli, ReplayOnSeveralThreadsWritesWhatOneThreadWrites) {
  const std::string dir = test::scratch_dir("cli_replay_threads");
  const std::string rig = test::source_path("config/rigs/body.yaml");
  // The body demo: ten joints, 20 s at 50 Hz.
  test::write_file(dir + "/s.yaml", test::read_file(test::source_path("config/scenarios/body_demo.yaml")));
  ASSERT_EQ(run_magdot({"simulate", "--rig", rig, "--scenario", dir + "/s.yaml", "--out", dir}).exit_code, 0);
  ASSERT_EQ(run_magdot({"calibrate", "bias", "--rig", rig, "--input", dir + "/bias.csv", "--out", dir + "/c.yaml"})
                .exit_code,
            0);
  for (const std::string smooth : {"none", "lag:0.2"}) {
    std::string out[3];
    for (int threads : {1, 2, 3}) {
      const std::string a = dir + "/a" + std::to_string(threads) + ".csv";
      const auto r = run_magdot({"replay", "--rig", rig, "--cal", dir + "/c.yaml", "--input", dir + "/session.csv",
                                 "--out", a, "--smooth", smooth, "--motion-noise", "400000", "--threads",
                                 std::to_string(threads)});
      ASSERT_EQ(r.exit_code, 0) << r.err;
      out[threads - 1] = test::read_file(a);
    }
    EXPECT_GT(lines(out[0]), 10 * 1000) << smooth;  // ten joints, 50 Hz, 20 s
    EXPECT_TRUE(out[1] == out[0]) << smooth << ": two threads wrote other rows than one";
    EXPECT_TRUE(out[2] == out[0]) << smooth << ": three threads wrote other rows than one";
  }
  const auto bad = run_magdot({"replay", "--rig", rig, "--input", dir + "/session.csv", "--out", dir + "/x.csv",
                               "--threads", "0"});
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("--threads"), std::string::npos) << bad.err;
}

// Issue 2: a 300 MB recording is summarised with peak memory under 64 MB.
TEST(Cli, RecordingInfoMemoryStaysFlatOn300MB) {
  // AddressSanitizer keeps freed memory in quarantine (256 MB): resident
  // memory is then the sanitizer's, and the Release build measures ours.
  if (test::kSanitizedBuild) GTEST_SKIP() << "memory is measured in the build without sanitizers";
  const std::string dir = test::scratch_dir("cli_big");
  const std::string path = dir + "/big.csv";
  FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("t_s,unit,sensor,bx_uT,by_uT,bz_uT,temp_C\n", f);
  const long target = 300L * 1000 * 1000;
  long written = 0, frame = 0;
  char row[160];
  while (written < target) {
    const double t = frame * 0.01;
    for (const char* unit : {"elbow_p", "elbow_d"}) {
      for (int s = 0; s < 10; ++s) {
        int n = std::snprintf(row, sizeof row, "%.6f,%s,%d,%.3f,%.3f,%.3f,%.3f\n", t, unit, s,
                              -123.456 + s, 45.678 - s, 1234.5 + (frame % 97), 30 + (frame % 1000) * 0.005);
        std::fwrite(row, 1, n, f);
        written += n;
      }
    }
    ++frame;
  }
  std::fclose(f);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  ASSERT_GE(st.st_size, target);

  auto r = run_magdot({"recording", "info", path});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find(std::to_string(frame)), std::string::npos) << r.out;
  std::printf("recording info on %.0f MB: peak RSS %.1f MB\n", st.st_size / 1e6, r.peak_rss_kb / 1024.0);
  EXPECT_LT(r.peak_rss_kb, 64 * 1024);
  std::remove(path.c_str());
}

}  // namespace
}  // namespace magdot
