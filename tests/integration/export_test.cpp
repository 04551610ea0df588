// `magdot export`: a recorded skeleton of the live body demo as BVH, read
// by three.js's own BVHLoader under Node (tests/js/check_bvh.mjs), and as
// an OpenSim .mot, read by a parser of the format written here; replayed
// angles as .mot; the URDF through urdfdom's check_urdf.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/geometry.h"
#include "common/results_csv.h"
#include "support/test_support.h"

namespace magdot::test {
namespace {

namespace fs = std::filesystem;

// The Node packages of tests/js (scripts/bootstrap.sh installs them).
std::string node_script(const std::string& script) {
  const std::string dir = source_path("tests/js");
  EXPECT_TRUE(fs::exists(dir + "/node_modules/three")) << "no tests/js/node_modules: run scripts/bootstrap.sh deps";
  return "node " + dir + "/" + script;
}

// An OpenSim Storage (.mot) file, parsed by the format's rules: a name
// line, key=value lines up to `endheader`, a tab-separated column line,
// then nRows rows of nColumns numbers.
struct Mot {
  std::string name;
  std::map<std::string, std::string> header;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  size_t column(const std::string& c) const {
    auto it = std::find(columns.begin(), columns.end(), c);
    EXPECT_NE(it, columns.end()) << "no column " << c;
    return static_cast<size_t>(it - columns.begin());
  }
};

Mot read_mot(const std::string& path) {
  Mot m;
  std::ifstream f(path);
  EXPECT_TRUE(std::getline(f, m.name));
  std::string line;
  while (std::getline(f, line) && line != "endheader") {
    const auto eq = line.find('=');
    EXPECT_NE(eq, std::string::npos) << "a header line without '=': " << line;
    if (eq != std::string::npos) m.header[line.substr(0, eq)] = line.substr(eq + 1);
  }
  EXPECT_EQ(line, "endheader");
  std::getline(f, line);
  std::stringstream cs(line);
  for (std::string c; std::getline(cs, c, '\t');) m.columns.push_back(c);
  while (std::getline(f, line)) {
    std::stringstream rs(line);
    std::vector<double> row;
    for (std::string v; std::getline(rs, v, '\t');) {
      size_t used = 0;
      row.push_back(std::stod(v, &used));
      EXPECT_EQ(used, v.size()) << "not a number: " << v;
    }
    EXPECT_EQ(row.size(), m.columns.size()) << line;
    m.rows.push_back(row);
  }
  return m;
}

// The recorder's skeleton.csv, frame by frame: segment -> pose.
std::vector<std::pair<double, std::map<std::string, Pose>>> skeleton_frames(const std::string& path) {
  std::vector<std::pair<double, std::map<std::string, Pose>>> frames;
  for (const auto& r : csv_rows(path)) {
    const double t = std::stod(r[0]);
    if (frames.empty() || frames.back().first != t) frames.push_back({t, {}});
    const Eigen::Quaterniond q(std::stod(r[6]), std::stod(r[7]), std::stod(r[8]), std::stod(r[9]));
    frames.back().second[r[2]] = {q.normalized().toRotationMatrix(),
                                  Eigen::Vector3d(std::stod(r[3]), std::stod(r[4]), std::stod(r[5]))};
  }
  return frames;
}

// The coordinates of config/rigs/body.yaml in the Rajagopal model's names
// (docs/formats.md), in the rig's joint order.
const std::vector<std::string> kBodyColumns = {
    "time",          "arm_flex_l",  "arm_add_l",     "arm_rot_l",      "elbow_flex_l",  "wrist_flex_l",
    "wrist_dev_l",   "wrist_rot_l", "hip_flexion_l", "hip_adduction_l", "hip_rotation_l", "knee_angle_l",
    "arm_flex_r",    "arm_add_r",   "arm_rot_r",     "elbow_flex_r",   "wrist_flex_r",  "wrist_dev_r",
    "wrist_rot_r",   "hip_flexion_r", "hip_adduction_r", "hip_rotation_r", "knee_angle_r"};

TEST(Export, ARecordedSkeletonAsBvhAndMotGivesItsRotations) {
  const DemoRun demo = live_body_demo("export_body", 90 + ::getpid() % 30, {{"MAGDOT_SPEED", "0"}});
  ASSERT_EQ(demo.run.exit_code, 0) << demo.run.out << demo.run.err;
  const std::string out = scratch_dir("export_files"), dir = demo.dir, skeleton = dir + "/skeleton.csv";
  const std::string rig = source_path("config/rigs/body.yaml");

  // BVH, through three.js: every joint's rotation within 0.01°.
  const RunResult bvh = run_magdot({"export", "--format", "bvh", "--rig", rig, "--input", skeleton, "--out", out + "/body.bvh"});
  ASSERT_EQ(bvh.exit_code, 0) << bvh.err;
  const RunResult three = sh(node_script("check_bvh.mjs") + " " + out + "/body.bvh " + skeleton + " 0.01 0.01");
  std::printf("%s", three.out.c_str());
  EXPECT_EQ(three.exit_code, 0) << three.out << three.err;
  EXPECT_NE(three.out.find("12 bones, frame time 0.020000 s"), std::string::npos) << three.out;

  // .mot, through the parser above: the header's counts, the mapping's
  // column names, and values that rebuild each joint's rotation.
  const RunResult mot = run_magdot({"export", "--format", "mot", "--rig", rig, "--input", skeleton, "--out", out + "/body.mot"});
  ASSERT_EQ(mot.exit_code, 0) << mot.err;
  const Mot m = read_mot(out + "/body.mot");
  const auto frames = skeleton_frames(skeleton);
  EXPECT_EQ(m.name, "body");
  EXPECT_EQ(m.header.at("version"), "1");
  EXPECT_EQ(m.header.at("inDegrees"), "yes");
  EXPECT_EQ(std::stoul(m.header.at("nRows")), m.rows.size());
  EXPECT_EQ(std::stoul(m.header.at("nColumns")), m.columns.size());
  EXPECT_EQ(m.columns, kBodyColumns);
  ASSERT_EQ(m.rows.size(), frames.size());
  // Written for the test: OpenSim's axes (x forward, y up, z right) from
  // the body's (x forward, y left, z up), and the Z-X-Y turn.
  const Eigen::Matrix3d to_os = (Eigen::Matrix3d() << 1, 0, 0, 0, 0, 1, 0, -1, 0).finished();
  auto turn = [](double z, double x, double y) -> Eigen::Matrix3d { return rot_z(z) * rot_x(x) * rot_y(y); };
  struct Ball { std::string parent, child, prefix[3]; };
  const std::vector<std::pair<std::string, Ball>> balls = {
      {"l", {"pelvis", "thigh_l", {"hip_flexion", "hip_adduction", "hip_rotation"}}},
      {"r", {"pelvis", "thigh_r", {"hip_flexion", "hip_adduction", "hip_rotation"}}},
      {"l", {"torso", "upper_arm_l", {"arm_flex", "arm_add", "arm_rot"}}},
      {"r", {"torso", "upper_arm_r", {"arm_flex", "arm_add", "arm_rot"}}},
      {"l", {"forearm_l", "hand_l", {"wrist_flex", "wrist_dev", "wrist_rot"}}},
      {"r", {"forearm_r", "hand_r", {"wrist_flex", "wrist_dev", "wrist_rot"}}}};
  // The hinges turn about y of their parent (the rig's proximal units are
  // turned −90° about x): elbow and knee flexion, by the body's rest pose.
  const std::vector<std::pair<std::string, std::pair<std::string, std::string>>> hinges = {
      {"elbow_flex_l", {"upper_arm_l", "forearm_l"}}, {"elbow_flex_r", {"upper_arm_r", "forearm_r"}},
      {"knee_angle_l", {"thigh_l", "shank_l"}},       {"knee_angle_r", {"thigh_r", "shank_r"}}};
  double worst_ball = 0, worst_hinge = 0, worst_t = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    const auto& row = m.rows[i];
    const auto& seg = frames[i].second;
    worst_t = std::max(worst_t, std::abs(row[0] - frames[i].first));
    for (const auto& [side, b] : balls) {
      const double sign = side == "l" ? -1 : 1;
      const Eigen::Matrix3d got_os = turn(row[m.column(b.prefix[0] + "_" + side)],
                                          sign * row[m.column(b.prefix[1] + "_" + side)],
                                          sign * row[m.column(b.prefix[2] + "_" + side)]);
      const Eigen::Matrix3d local = seg.at(b.parent).R.transpose() * seg.at(b.child).R;
      worst_ball = std::max(worst_ball, rotation_between_deg(got_os, to_os * local * to_os.transpose()));
    }
    for (const auto& [col, pc] : hinges) {
      const Eigen::Matrix3d local = seg.at(pc.first).R.transpose() * seg.at(pc.second).R;
      worst_hinge = std::max(worst_hinge, rotation_between_deg(rot_y(row[m.column(col)]), local));
    }
  }
  std::printf("mot: %zu rows; worst 2-DoF rotation %.2g deg, hinge %.2g deg, time %.2g s\n", m.rows.size(), worst_ball,
              worst_hinge, worst_t);
  EXPECT_LT(worst_ball, 0.01);
  EXPECT_LT(worst_hinge, 0.01);
  EXPECT_LT(worst_t, 1e-6);
}

// From replayed (here: true) angles, the hinges' columns are their θ.
TEST(Export, JointAnglesAsMotCarryTheHingesTheta) {
  const std::string dir = scratch_dir("export_angles"), rig = source_path("config/rigs/body.yaml");
  ASSERT_EQ(run_magdot({"simulate", "--rig", rig, "--scenario", source_path("config/scenarios/body_demo.yaml"), "--out", dir})
                .exit_code, 0);
  const RunResult r = run_magdot({"export", "--format", "mot", "--rig", rig, "--input", dir + "/truth.csv", "--out", dir + "/a.mot"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Mot m = read_mot(dir + "/a.mot");
  EXPECT_EQ(m.columns, kBodyColumns);
  std::map<std::pair<double, std::string>, double> theta;
  for (const auto& a : read_angles(dir + "/truth.csv")) theta[{a.t_s, a.joint}] = a.theta_deg;
  ASSERT_EQ(m.rows.size(), 1001u);
  double worst = 0;
  for (const auto& row : m.rows)
    for (const char* j : {"elbow_l", "elbow_r", "knee_l", "knee_r"}) {
      const std::string col = std::string(j[0] == 'e' ? "elbow_flex_" : "knee_angle_") + j[std::strlen(j) - 1];
      worst = std::max(worst, std::abs(row[m.column(col)] - theta.at({row[0], j})));
    }
  EXPECT_LT(worst, 1e-6);
}

// Bad input: one line naming the file and what is wrong, exit 1.
TEST(Export, BadInputIsRefusedByName) {
  const std::string dir = scratch_dir("export_bad"), rig = source_path("config/rigs/body.yaml");
  write_file(dir + "/unknown.csv", "t_s,joint,theta_deg,phi_deg\n0.0,ankle_l,10,\n");
  write_file(dir + "/uneven.csv", "t_s,joint,theta_deg,phi_deg\n0.0,elbow,10,\n0.02,elbow,11,\n0.05,elbow,12,\n");
  const RunResult a = run_magdot({"export", "--format", "mot", "--rig", rig, "--input", dir + "/unknown.csv", "--out", dir + "/o"});
  EXPECT_EQ(a.exit_code, 1);
  EXPECT_NE(a.err.find("unknown.csv:2"), std::string::npos) << a.err;
  EXPECT_NE(a.err.find("ankle_l"), std::string::npos) << a.err;
  const RunResult b = run_magdot({"export", "--format", "bvh", "--rig", source_path("config/rigs/elbow.yaml"), "--input",
                                  dir + "/uneven.csv", "--out", dir + "/o"});
  EXPECT_EQ(b.exit_code, 1);
  EXPECT_NE(b.err.find("evenly spaced"), std::string::npos) << b.err;
  EXPECT_FALSE(fs::exists(dir + "/o"));
  const RunResult c = run_magdot({"export", "--format", "urdf", "--rig", rig, "--input", dir + "/uneven.csv", "--out", dir + "/o"});
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("--input"), std::string::npos) << c.err;
}

TEST(Export, TheUrdfPassesCheckUrdf) {
  const std::string dir = scratch_dir("export_urdf");
  for (const char* r : {"body", "elbow", "shoulder", "knee"}) {
    const std::string rig = source_path(std::string("config/rigs/") + r + ".yaml"), file = dir + "/" + r + ".urdf";
    const RunResult e = run_magdot({"export", "--format", "urdf", "--rig", rig, "--out", file});
    ASSERT_EQ(e.exit_code, 0) << e.err;
    const RunResult c = sh("check_urdf " + file);
    EXPECT_EQ(c.exit_code, 0) << r << ": " << c.out << c.err;
    EXPECT_NE(c.out.find(std::string("robot name is: ") + r), std::string::npos) << c.out;
  }
}

}  // namespace
}  // namespace magdot::test
