// DDS Security end to end: `magdot security` makes a CA, the governance and
// one identity per participant, with permissions that follow the data flow;
// the live elbow then runs secured and gives replay's angles, while a plain
// participant on the same domain receives nothing, and a participant with a
// valid certificate but no permission to read the angles gets none.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

#include "common/results_csv.h"
#include "support/test_support.h"

namespace magdot::test {
namespace {

std::string domain() { return std::to_string(60 + ::getpid() % 40); }

TEST(Security, TheSecuredElbowGivesReplaysAnglesAndNoOneElseReadsThem) {
  const CalibratedSession e = elbow_sweep("security", 7, 4, 1);
  const std::string dir = scratch_dir("security_ca") + "/domain";
  RunResult r = run_magdot({"security", "init", dir});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  struct Identity {
    const char *name, *publish, *subscribe;
  };
  for (const Identity& id : {Identity{"acquisition", "magdot/raw,magdot/status", "magdot/stream_position"},
                             Identity{"calibration", "magdot/calibrated,magdot/calibration,magdot/status,"
                                                     "magdot/stream_position", "magdot/raw"},
                             Identity{"tracking", "magdot/joint_angles,magdot/magnet_pose,magdot/status",
                                      "magdot/calibrated,magdot/calibration"},
                             Identity{"recorder", "", "magdot/joint_angles"},
                             Identity{"snoop", "", "magdot/status"}}) {
    std::vector<std::string> args{"security", "add", dir, id.name};
    if (*id.publish) args.insert(args.end(), {"--publish", id.publish});
    args.insert(args.end(), {"--subscribe", id.subscribe});
    r = run_magdot(args);
    ASSERT_EQ(r.exit_code, 0) << id.name << ": " << r.err;
  }
  // A second init never replaces the CA.
  r = run_magdot({"security", "init", dir});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("not replaced"), std::string::npos) << r.err;

  const std::string d = domain(), live = e.dir + "/secured.csv";
  auto as = [&](const std::string& who) { return dir + "/" + who; };
  // The outsiders listen first: a plain participant, and one whose
  // permissions do not grant the angles.
  Process open_echo("magdot", {"echo", "magdot/joint_angles", "--domain", d, "--timeout", "300", "--out",
                               e.dir + "/open.csv"});
  const RunResult snoop = Process("magdot", {"echo", "magdot/joint_angles", "--domain", d, "--security",
                                             as("snoop"), "--timeout", "5", "--out", e.dir + "/snoop.csv"})
                              .finish(false, 60);
  Process echo("magdot", {"echo", "magdot/joint_angles", "--domain", d, "--security", as("recorder"), "--idle", "2",
                          "--timeout", "120", "--out", live});
  Process tracking("magdot-tracking", {"--rig", e.rig, "--domain", d, "--security", as("tracking"),
                                       "--wait-subscribers", "1", "--reorder-window", "5"});
  Process calibration("magdot-calibration", {"--rig", e.rig, "--cal", e.cal, "--domain", d, "--security",
                                             as("calibration"), "--wait-subscribers", "1"});
  Process acquisition("magdot-acquisition", {"--rig", e.rig, "--input", e.session, "--speed", "0", "--domain", d,
                                             "--security", as("acquisition"), "--wait-subscribers", "1"});
  const RunResult acq = acquisition.finish(false, 120);
  const RunResult ech = echo.finish(false, 150);
  const RunResult trk = tracking.finish(true, 10), cal = calibration.finish(true, 10);
  const RunResult open = open_echo.finish(true, 10);
  ASSERT_EQ(acq.exit_code, 0) << acq.err;
  ASSERT_EQ(ech.exit_code, 0) << ech.err;
  EXPECT_EQ(trk.exit_code, 0) << trk.err;
  EXPECT_EQ(cal.exit_code, 0) << cal.err;
  // Secured, the services say nothing of an open domain.
  EXPECT_EQ(trk.err.find("security off"), std::string::npos) << trk.err;

  const auto a = read_angles(live), b = read_angles(e.replay);
  ASSERT_EQ(a.size(), b.size()) << ech.err << trk.err;
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].joint, b[i].joint);
    ASSERT_DOUBLE_EQ(a[i].t_s, b[i].t_s);
    worst = std::max(worst, std::abs(a[i].theta_deg - b[i].theta_deg));
  }
  EXPECT_LE(worst, 2e-4);  // as open (services_test): the topics carry readings as float
  // The plain participant heard nothing of the secured domain.
  EXPECT_EQ(count_in(open.err, "echo", "received"), 0) << open.err;
  // The valid identity without the permission gets no reader of the angles.
  EXPECT_EQ(snoop.exit_code, 1) << snoop.err;
  EXPECT_NE(snoop.err.find("magdot/joint_angles: cannot create a reader (the identity"), std::string::npos) << snoop.err;
  EXPECT_EQ(count_in(snoop.err, "echo", "received"), -1) << snoop.err;
  std::printf("secured: %zu angles as replay's (at most %.2g deg apart); plain participant: %ld samples; "
              "unpermitted reader: %s",
              a.size(), worst, count_in(open.err, "echo", "received"), snoop.err.c_str());
}

}  // namespace
}  // namespace magdot::test
