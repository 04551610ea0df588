// The Debian packages as a user meets them: CPack builds magdot,
// magdot-dev and magdot-tracking-dev from this build, lintian finds no error in them, and all
// install into a fresh Debian 12 (debootstrap, scripts/debian_base.sh) with
// apt resolving their dependencies from Debian's archive. There, the
// installed magdot replays the elbow to the same bytes as this build tree,
// and the installed services, run live, give the same angles.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <regex>

#include "common/build_info.h"
#include "common/results_csv.h"
#include "support/bound_table.h"
#include "support/test_support.h"

namespace magdot::test {
namespace {

namespace fs = std::filesystem;

// A program of the fresh system, run in it (chroot) with `env` set.
std::vector<std::string> in_root(const std::string& root, const std::vector<std::string>& env,
                                 const std::vector<std::string>& command) {
  std::vector<std::string> args{root, "/usr/bin/env"};
  args.insert(args.end(), env.begin(), env.end());
  args.insert(args.end(), command.begin(), command.end());
  return args;
}

TEST(Package, DebsInstallIntoAFreshDebianAndRunTheLiveElbow) {
  if (::geteuid() != 0) GTEST_SKIP() << "debootstrap and chroot need root";
  if (kSanitizedBuild) GTEST_SKIP() << "the packages are of the Release build";
  const std::string work = scratch_dir("package");

  // The packages, from this build.
  RunResult r = sh("cd '" + build_dir() + "' && cpack -G DEB -B '" + work + "/debs' 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const std::string version = build_info::kVersion;
  std::string debs, in_work;  // here, and where the fresh system sees them
  for (const char* name : {"magdot_", "magdot-dev_", "magdot-tracking-dev_"}) {
    bool found = false;
    for (const auto& f : fs::directory_iterator(work + "/debs"))
      if (f.path().filename().string().rfind(std::string(name) + version + "_", 0) == 0) {
        debs += " '" + f.path().string() + "'";
        in_work += " /work/" + f.path().filename().string();
        found = true;
      }
    ASSERT_TRUE(found) << name << version << "_*.deb not made:\n" << r.out;
  }

  // lintian: warnings are printed, an error fails.
  r = sh("lintian --tag-display-limit 0" + debs + " 2>&1");
  std::printf("lintian:\n%s", r.out.c_str());
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_FALSE(std::regex_search(r.out, std::regex("(^|\n)E: "))) << r.out;

  // A fresh Debian 12, the packages installed by apt from Debian's archive.
  const std::string root = work + "/root";
  r = sh("bash '" + source_path("scripts/debian_base.sh") + "' '" + root + "' 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  r = sh("mkdir -p '" + root + "/work' && cp" + debs + " '" + root + "/work/' && cp /etc/resolv.conf '" + root +
         "/etc/resolv.conf' && chroot '" + root + "' apt-get update -qq 2>&1 && chroot '" + root +
         "' env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends" + in_work + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  r = sh("chroot '" + root + "' magdot --version");
  EXPECT_EQ(r.out, "magdot " + version + "\n") << r.err;
  r = sh("chroot '" + root + "' ls /usr/share/magdot/rigs/elbow.yaml /usr/share/magdot/idl/magdot.idl " +
         "/usr/include/magdot/client.h /usr/lib/cmake/magdot/magdotConfig.cmake");
  EXPECT_EQ(r.exit_code, 0) << r.err;

  // The SDK and the tracking library from /usr: the examples build there
  // with CMake and with pkg-config, and the bound is this build's.
  r = sh("mkdir -p '" + root + "/work/examples' && cp -r '" + source_path("examples/subscriber") + "' '" +
         source_path("examples/bound") + "' '" + root + "/work/examples/' && chroot '" + root +
         "' env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends cmake make g++ " +
         "pkg-config 2>&1 && chroot '" + root + "' sh -c 'cmake -S /work/examples/subscriber -B /work/sub " +
         "-DCMAKE_BUILD_TYPE=Release && cmake --build /work/sub && cmake -S /work/examples/bound -B /work/bound " +
         "-DCMAKE_BUILD_TYPE=Release && cmake --build /work/bound && g++ -std=c++17 -O1 " +
         "/work/examples/subscriber/main.cpp -o /work/pc_subscriber $(pkg-config --cflags --libs magdot)' 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const RunResult there = sh("chroot '" + root + "' /work/bound/magdot_bound /usr/share/magdot/rigs/elbow.yaml elbow");
  ASSERT_EQ(there.exit_code, 0) << there.err;
  std::printf("installed magdot::tracking, built in the fresh system, the elbow's bound:\n%s", there.out.c_str());
  EXPECT_EQ(there.out, bound_table(load_rig(source_path("config/rigs/elbow.yaml")), "elbow"));

  // The elbow's session, simulated and calibrated by this build, replayed
  // there by the installed magdot: the same bytes.
  const CalibratedSession e = elbow_sweep("package_elbow", 6, 4, 1);
  for (const std::string& f : {e.rig, e.cal, e.session}) fs::copy_file(f, root + "/work/" + fs::path(f).filename().string());
  fs::copy_file(source_path("tests/support/fastdds_loopback.xml"), root + "/work/fastdds_loopback.xml");
  const std::string rig = "/work/" + fs::path(e.rig).filename().string();
  const std::string cal = "/work/" + fs::path(e.cal).filename().string();
  const std::string session = "/work/" + fs::path(e.session).filename().string();
  r = sh("chroot '" + root + "' magdot replay --rig " + rig + " --cal " + cal + " --input " + session +
         " --out /work/replay.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_file(root + "/work/replay.csv"), read_file(e.replay)) << "the installed magdot replays otherwise";

  // The live elbow from the installed services.
  const std::vector<std::string> env{"FASTRTPS_DEFAULT_PROFILES_FILE=/work/fastdds_loopback.xml",
                                     "MAGDOT_DOMAIN=" + std::to_string(160 + ::getpid() % 40)};
  Process echo("/usr/sbin/chroot", in_root(root, env, {"magdot", "echo", "magdot/joint_angles", "--idle", "2",
                                                        "--timeout", "120", "--out", "/work/live.csv"}));
  Process tracking("/usr/sbin/chroot", in_root(root, env, {"magdot-tracking", "--rig", rig, "--wait-subscribers",
                                                            "1", "--reorder-window", "5"}));
  Process calibration("/usr/sbin/chroot",
                      in_root(root, env, {"magdot-calibration", "--rig", rig, "--cal", cal, "--wait-subscribers", "1"}));
  Process acquisition("/usr/sbin/chroot", in_root(root, env, {"magdot-acquisition", "--rig", rig, "--input", session,
                                                               "--speed", "0", "--wait-subscribers", "1"}));
  const RunResult acq = acquisition.finish(false, 120);
  const RunResult ech = echo.finish(false, 150);
  const RunResult trk = tracking.finish(true, 10), calr = calibration.finish(true, 10);
  ASSERT_EQ(acq.exit_code, 0) << acq.err;
  ASSERT_EQ(ech.exit_code, 0) << ech.err;
  EXPECT_EQ(trk.exit_code, 0) << trk.err;
  EXPECT_EQ(calr.exit_code, 0) << calr.err;
  const AngleMatch m = compare_angles(root + "/work/live.csv", e.replay);
  ASSERT_EQ(m.mismatch, "") << ech.err << trk.err;
  // As in the build tree (services_test): the topics carry readings as float.
  EXPECT_LE(m.worst_theta_deg, 2e-4);
  std::printf("installed: %zu live angles, at most %.2g deg from the build tree's replay\n", m.rows, m.worst_theta_deg);
}

}  // namespace
}  // namespace magdot::test
