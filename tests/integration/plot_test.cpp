// magdot plot: the figures of a replay against the truth and the bound,
// as files a browser and an image viewer open: PNG with its signature and
// size, SVG whose estimate trace has one point per frame.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "support/test_support.h"

namespace magdot::test {
namespace {

namespace fs = std::filesystem;

// A PNG's width and height from its IHDR chunk, or {0, 0}.
std::pair<unsigned, unsigned> png_size(const std::string& path) {
  const std::string b = read_file(path);
  if (b.size() < 24 || b.rfind("\x89PNG\r\n\x1a\n", 0) != 0 || b.substr(12, 4) != "IHDR") return {0, 0};
  auto be = [&](size_t at) {
    return (unsigned(uint8_t(b[at])) << 24) | (unsigned(uint8_t(b[at + 1])) << 16) | (unsigned(uint8_t(b[at + 2])) << 8) |
           unsigned(uint8_t(b[at + 3]));
  };
  return {be(16), be(20)};
}

// The points of the first path of gnuplot's group titled `title`, less the
// two of its key sample.
long trace_points(const std::string& svg, const std::string& title) {
  const size_t g = svg.find("<title>" + title + "</title>");
  if (g == std::string::npos) return -1;
  const size_t d = svg.find(" d='", g);
  const std::string path = svg.substr(d + 4, svg.find('\'', d + 4) - d - 4);
  long n = 0;
  for (char c : path) n += c == 'M' || c == 'L';
  return n - 2;
}

TEST(Plot, TheFiguresOfAReplayAreImagesWithEveryFrame) {
  const CalibratedSession e = elbow_sweep("plot", 4, 6, 2);
  const std::string out = scratch_dir("plot_figures") + "/figures", bound = e.dir + "/crlb.csv";
  ASSERT_EQ(run_magdot({"crlb", "--rig", e.rig, "--scenario", e.scenario, "--out", bound}).exit_code, 0);
  const RunResult r = run_magdot({"plot", "--angles", e.replay, "--truth", e.truth, "--crlb", bound, "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("5 figures (10 files)"), std::string::npos) << r.out;
  for (const char* f : {"elbow_theta", "elbow_error_vs_angle", "elbow_error_histogram", "elbow_error_windows", "elbow_bound"}) {
    const std::string base = out + "/" + f;
    EXPECT_EQ(png_size(base + ".png"), std::make_pair(1000u, 500u)) << f;
    const std::string svg = read_file(base + ".svg");
    EXPECT_EQ(svg.rfind("<?xml", 0), 0u) << f;
    EXPECT_NE(svg.find("<svg "), std::string::npos) << f;
    EXPECT_NE(svg.find("</svg>"), std::string::npos) << f;
  }
  const long frames = static_cast<long>(csv_rows(e.replay).size());
  EXPECT_GT(frames, 500);
  EXPECT_EQ(trace_points(read_file(out + "/elbow_theta.svg"), "θ estimate"), frames);
  EXPECT_EQ(trace_points(read_file(out + "/elbow_theta.svg"), "truth"), frames);
  for (const auto& entry : fs::directory_iterator(out))
    EXPECT_NE(entry.path().filename().string()[0], '.') << "a temporary left: " << entry.path();
}

TEST(Plot, BadInputIsRefusedByName) {
  const CalibratedSession e = elbow_sweep("plot_bad", 4, 6, 1);
  const std::string dir = scratch_dir("plot_bad_out");
  const RunResult j = run_magdot({"plot", "--angles", e.replay, "--joint", "knee", "--out", dir + "/f"});
  EXPECT_EQ(j.exit_code, 1);
  EXPECT_NE(j.err.find("--joint: no rows of joint 'knee'"), std::string::npos) << j.err;
  write_file(dir + "/a.csv", "t_s,joint,theta_deg\n0,elbow,x\n");
  const RunResult n = run_magdot({"plot", "--angles", dir + "/a.csv", "--out", dir + "/f"});
  EXPECT_EQ(n.exit_code, 1);
  EXPECT_NE(n.err.find("a.csv:2"), std::string::npos) << n.err;
}

}  // namespace
}  // namespace magdot::test
