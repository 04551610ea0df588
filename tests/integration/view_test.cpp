// magdot view in headless Chromium (tests/js/check_view.mjs, puppeteer-core
// over Debian's chromium): live beside the body demo, and playing back a
// recorded skeleton. What the page draws, read from its own state, must be
// the skeleton the project's recorder wrote at the same stamp (1 mm,
// 0.1°); its status panel must show the four services; it loads with no
// network and no console error. Screenshots go to BUILD/view/.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <set>

#include "common/geometry.h"
#include "support/test_support.h"

namespace magdot::test {
namespace {

namespace fs = std::filesystem;

std::string t_key(double t_s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6f", t_s);
  return b;
}

struct Drawn {
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
};

// t_s text -> segment -> pose, from CSV rows holding x,y,z,qw,qx,qy,qz at `at`.
std::map<std::string, std::map<std::string, Drawn>> poses(const std::string& path, bool stamp_ns) {
  std::map<std::string, std::map<std::string, Drawn>> out;
  const size_t at = stamp_ns ? 2 : 3, seg = stamp_ns ? 1 : 2;
  for (const auto& r : csv_rows(path)) {
    const double t = stamp_ns ? std::stod(r[0]) * 1e-9 : std::stod(r[0]);
    out[t_key(t)][r[seg]] = {Eigen::Vector3d(std::stod(r[at]), std::stod(r[at + 1]), std::stod(r[at + 2])),
                             Eigen::Quaterniond(std::stod(r[at + 3]), std::stod(r[at + 4]), std::stod(r[at + 5]),
                                                std::stod(r[at + 6])).normalized()};
  }
  return out;
}

// Every drawn pose against the recorder's at its stamp; returns the stamps compared.
size_t expect_drawn_as_recorded(const std::string& snapshots, const std::string& skeleton_csv) {
  const auto want = poses(skeleton_csv, false), got = poses(snapshots, true);
  double mm = 0, deg = 0;
  for (const auto& [t, segs] : got) {
    auto w = want.find(t);
    EXPECT_NE(w, want.end()) << "the page drew a skeleton at " << t << " s, which the recorder has not";
    if (w == want.end()) continue;
    EXPECT_EQ(segs.size(), w->second.size()) << t;
    for (const auto& [s, d] : segs) {
      const Drawn& r = w->second.at(s);
      mm = std::max(mm, (d.p - r.p).norm());
      deg = std::max(deg, rad2deg(d.q.angularDistance(r.q)));
    }
  }
  std::printf("view: %zu skeletons drawn as recorded: worst %.3g mm, %.3g deg\n", got.size(), mm, deg);
  EXPECT_LT(mm, 1.0);
  EXPECT_LT(deg, 0.1);
  return got.size();
}

std::string node(const std::string& script) {
  EXPECT_TRUE(fs::exists(source_path("tests/js/node_modules/puppeteer-core"))) << "run scripts/bootstrap.sh deps";
  return source_path("tests/js/" + script);
}

// The viewer's address from its first line ("magdot view: http://…/").
std::string url_of(Process& view) {
  EXPECT_TRUE(view.wait_for_output("magdot view: http://", 60)) << view.output();
  std::smatch m;
  const std::string out = view.output();
  EXPECT_TRUE(std::regex_search(out, m, std::regex("http://[0-9.]+:[0-9]+/"))) << out;
  return m.str();
}

bool is_png(const std::string& path) { return fs::exists(path) && read_file(path).rfind("\x89PNG\r\n\x1a\n", 0) == 0; }

TEST(View, TheLiveBodyInTheBrowserIsTheRecordedSkeleton) {
  const std::string shots = build_dir() + "/view";
  fs::create_directories(shots);
  const int domain = 120 + ::getpid() % 30;
  ::setenv("MAGDOT_DOMAIN", std::to_string(domain).c_str(), 1);
  const std::string rig = source_path("config/rigs/body.yaml");
  Process view(MAGDOT_BIN, {"view", "--rig", rig, "--port", "0"});
  const std::string url = url_of(view);
  Process page("/usr/bin/env", {"node", node("check_view.mjs"), url, "live", shots, "4", "240"});
  ASSERT_TRUE(page.wait_for_output("ready", 90)) << page.output();
  // The viewer reads the angles and the skeleton: the services wait for it too.
  const DemoRun demo = live_body_demo("view_live", domain, {{"MAGDOT_EXTRA_READERS", "1"}});
  ASSERT_EQ(demo.run.exit_code, 0) << demo.run.out << demo.run.err;
  const RunResult p = page.finish(false, 120);
  std::printf("%s", p.out.c_str());
  EXPECT_EQ(p.exit_code, 0) << p.out << p.err;
  const RunResult v = view.finish(true, 30);
  EXPECT_EQ(v.exit_code, 0) << v.err;
  // The page is sampled as fast as a loaded browser answers: 18 skeletons
  // beside two busy loops, about 90 on an idle machine.
  EXPECT_GE(expect_drawn_as_recorded(shots + "/snapshots.csv", demo.dir + "/skeleton.csv"), 5u);
  const std::string services = read_file(shots + "/services.txt");
  for (const char* s : {"acquisition", "calibration", "tracking", "body_model"})
    EXPECT_NE(services.find(s), std::string::npos) << s << " not in the status panel: " << services;
  EXPECT_TRUE(is_png(shots + "/view_live.png"));
}

TEST(View, ARecordedSkeletonPlaysBackAsRecorded) {
  const std::string shots = build_dir() + "/view";
  fs::create_directories(shots);
  const DemoRun demo = live_body_demo("view_playback", 150 + ::getpid() % 30, {{"MAGDOT_SPEED", "0"}, {"MAGDOT_MCAP", "1"}});
  ASSERT_EQ(demo.run.exit_code, 0) << demo.run.out << demo.run.err;
  const std::string dir = demo.dir, rig = source_path("config/rigs/body.yaml");
  // At full speed how many skeletons come depends on how the joints' frames
  // interleave (body_model/cadence.h): the viewer holds every one recorded.
  const size_t recorded = poses(dir + "/skeleton.csv", false).size();
  EXPECT_GT(recorded, 100u);
  // The recorder's CSV and the MCAP file's skeleton channel alike.
  for (const std::string& file : {dir + "/skeleton.csv", dir + "/live.mcap"}) {
    Process view(MAGDOT_BIN, {"view", "--rig", rig, "--port", "0", "--playback", file});
    const std::string url = url_of(view);
    EXPECT_NE(view.output().find("playback, " + std::to_string(recorded) + " skeletons"), std::string::npos)
        << view.output();
    const RunResult p = sh("node " + node("check_view.mjs") + " " + url + " playback " + shots, 120);
    std::printf("%s", p.out.c_str());
    EXPECT_EQ(p.exit_code, 0) << p.out << p.err;
    EXPECT_EQ(view.finish(true, 30).exit_code, 0);
    EXPECT_EQ(expect_drawn_as_recorded(shots + "/snapshots.csv", dir + "/skeleton.csv"), 4u) << file;
    EXPECT_TRUE(is_png(shots + "/view_playback.png"));
  }
}

}  // namespace
}  // namespace magdot::test
