// The subscriber SDK as another project uses it: this build installed into
// a staging prefix, examples/subscriber built against it with
// find_package(magdot) and with pkg-config, and a Cyclone DDS C subscriber
// built from the installed IDL alone: each receives the live elbow's joint
// angles from the services, equal to `magdot replay`'s.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "common/results_csv.h"
#include "support/bound_table.h"
#include "support/test_support.h"

namespace magdot::test {
namespace {

std::string domain() { return std::to_string(120 + ::getpid() % 40); }

// The subscriber `program` reading `want`'s angles from the live elbow.
void receives_the_live_elbow(const std::string& program, const CalibratedSession& e) {
  ::setenv("MAGDOT_DOMAIN", domain().c_str(), 1);
  constexpr int kAngles = 40;
  Process sub(program, {std::to_string(kAngles), "30"});
  Process tracking("magdot-tracking", {"--rig", e.rig, "--wait-subscribers", "1"});
  Process calibration("magdot-calibration", {"--rig", e.rig, "--cal", e.cal, "--wait-subscribers", "1"});
  Process acquisition("magdot-acquisition", {"--rig", e.rig, "--input", e.session, "--speed", "0", "--wait-subscribers", "1"});
  const RunResult got = sub.finish(false, 120);
  acquisition.finish(true, 10);
  tracking.finish(true, 10);
  calibration.finish(true, 10);
  ASSERT_EQ(got.exit_code, 0) << got.err;
  std::map<long long, double> want;
  for (const auto& r : read_angles(e.replay)) want[std::llround(r.t_s * 1e6)] = r.theta_deg;
  std::istringstream in(got.out);
  double t = 0, theta = 0;
  std::string joint, phi;
  int n = 0;
  while (in >> t >> joint >> theta >> phi) {
    ++n;
    EXPECT_EQ(joint, "elbow");
    EXPECT_EQ(phi, "-");
    const auto it = want.find(std::llround(t * 1e6));
    ASSERT_NE(it, want.end()) << "an angle at " << t << " s that replay has not";
    EXPECT_NEAR(theta, it->second, 1e-3) << t;
  }
  EXPECT_EQ(n, kAngles) << got.out << got.err;
  std::printf("%s: %d live angles, each equal to replay's\n", std::filesystem::path(program).filename().c_str(), n);
}

// This build installed into a fresh staging prefix, its path.
std::string staged(const std::string& name) {
  const std::string stage = scratch_dir(name);
  const RunResult r = sh("cmake --install '" + build_dir() + "' --prefix '" + stage + "'");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  return stage;
}

// examples/NAME built against the prefix `stage` with find_package(magdot), in `work`.
RunResult build_example(const std::string& name, const std::string& stage, const std::string& work) {
  return sh("cmake -S '" + source_path("examples/" + name) + "' -B '" + work + "' -DCMAKE_BUILD_TYPE=Release " +
            "-DCMAKE_PREFIX_PATH='" + stage + "' && cmake --build '" + work + "'");
}

TEST(Sdk, AnInstalledPackageBuildsASubscriberThatReadsTheLiveAngles) {
  // An instrumented library needs the sanitizer's runtime in whatever links it.
  if (kSanitizedBuild) GTEST_SKIP() << "the installed libraries of a sanitized build are not for other programs";
  const CalibratedSession e = elbow_sweep("sdk", 4, 4, 1);
  const std::string stage = staged("sdk_stage"), work = scratch_dir("sdk_build");
  // With CMake: find_package(magdot).
  RunResult r = build_example("subscriber", stage, work + "/cmake");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  receives_the_live_elbow(work + "/cmake/magdot_subscriber", e);
  // With pkg-config, from the prefix the .pc file was found in.
  r = sh("g++ -std=c++17 -O1 '" + source_path("examples/subscriber/main.cpp") + "' -o '" + work + "/pc_subscriber' " +
         "$(PKG_CONFIG_PATH='" + stage + "/lib/pkgconfig' pkg-config --define-prefix --cflags --libs magdot)");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  receives_the_live_elbow(work + "/pc_subscriber", e);
  // Cyclone DDS in C, from the installed IDL alone.
  r = sh("cmake -S '" + source_path("examples/cyclone_subscriber") + "' -B '" + work + "/cyclone' " +
         "-DMAGDOT_IDL='" + stage + "/share/magdot/idl/magdot.idl' && cmake --build '" + work + "/cyclone'");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  ::setenv("CYCLONEDDS_URI", kCycloneLoopback, 1);
  receives_the_live_elbow(work + "/cyclone/magdot_cyclone_subscriber", e);
}

// A program linking the installed tracking library (examples/bound) gives
// the bound this build's library gives, to the last printed digit.
TEST(Sdk, AnInstalledTrackingLibraryGivesTheBuildTreesBound) {
  if (kSanitizedBuild) GTEST_SKIP() << "the installed libraries of a sanitized build are not for other programs";
  const std::string stage = staged("sdk_tracking_stage"), work = scratch_dir("sdk_tracking_build");
  RunResult r = build_example("bound", stage, work);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  r = sh("'" + work + "/magdot_bound' '" + stage + "/share/magdot/rigs/elbow.yaml' elbow");
  ASSERT_EQ(r.exit_code, 0) << r.err;

  EXPECT_EQ(r.out, bound_table(load_rig(source_path("config/rigs/elbow.yaml")), "elbow"));
  std::printf("installed magdot::tracking, the elbow's bound:\n%s", r.out.c_str());
}

}  // namespace
}  // namespace magdot::test
