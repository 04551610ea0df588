// The body in ROS 2's tools. On the wire: the live body demo with
// magdot-ros2-bridge, read by a ROS 2 subscriber (tests/interop/
// cyclone_ros2_peer.c: Cyclone DDS, types from ROS 2's message definitions
// through idlc). In a file: the demo recorded by `magdot echo --format
// mcap`, read by Foxglove's MCAP and CDR readers (tests/js/check_mcap.mjs).
// Either way the joint states and transforms must give the skeleton the
// project's own recorder wrote, and the URDF must pass urdfdom's check_urdf;
// the file's own topics must hold what the recorders wrote, and its raw
// frames replay as the recording does.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <array>
#include <functional>
#include <tuple>

#include "common/kinematics.h"
#include "common/results_csv.h"
#include "common/rig.h"
#include "ros2/robot_model.h"
#include "support/test_support.h"

namespace magdot::test {
namespace {

using Stamped = std::map<std::string, std::map<std::string, Pose>>;  // t_s text -> segment -> pose

std::string t_key(double t_s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6f", t_s);
  return b;
}

Pose pose_of(const std::vector<std::string>& r, size_t at, double to_mm, bool wxyz) {
  const Eigen::Vector3d t(std::stod(r[at]), std::stod(r[at + 1]), std::stod(r[at + 2]));
  const double a = std::stod(r[at + 3]), b = std::stod(r[at + 4]), c = std::stod(r[at + 5]), d = std::stod(r[at + 6]);
  const Eigen::Quaterniond q = wxyz ? Eigen::Quaterniond(a, b, c, d) : Eigen::Quaterniond(d, a, b, c);
  return {q.normalized().toRotationMatrix(), t * to_mm};
}

// The recorder's skeleton.csv: t_s,body,segment,x_mm,y_mm,z_mm,qw,qx,qy,qz.
Stamped skeleton_poses(const std::string& path) {
  Stamped s;
  for (const auto& r : csv_rows(path)) s[r[0]][r[2]] = pose_of(r, 3, 1.0, true);
  return s;
}

// Worst position (mm) and rotation (°) difference of `got` from `want`, over
// the segments of `want`.
std::pair<double, double> worst(const std::map<std::string, Pose>& got, const std::map<std::string, Pose>& want) {
  double mm = 0, deg = 0;
  for (const auto& [seg, p] : want) {
    auto it = got.find(seg);
    if (it == got.end()) return {INFINITY, INFINITY};
    mm = std::max(mm, (it->second.t - p.t).norm());
    deg = std::max(deg, rotation_between_deg(it->second.R, p.R));
  }
  return {mm, deg};
}

// What a ROS 2 reader took of the live body demo in `dir` (`ros_dir`:
// joint_states.csv, tf.csv, tf_static.csv, robot_description.urdf): the tf
// tree and the joint states give the recorded skeleton, the joint states
// are the live angles, and the URDF is `magdot export`'s and passes
// check_urdf.
void expect_ros2_of_the_skeleton(const std::string& what, const std::string& ros_dir, const std::string& dir,
                                 const std::string& out) {
  const Stamped want = skeleton_poses(dir + "/skeleton.csv");
  // At full speed how many skeletons come depends on how the joints' frames
  // interleave (body_model/cadence.h): 976 to 1,001 of 1,001 in the suite's runs.
  ASSERT_GT(want.size(), 500u);
  const Rig rig = load_rig(source_path("config/rigs/body.yaml"));
  const ros2::RobotModel model = ros2::robot_model(rig, build_body(rig, default_geometry(rig)), "body");

  // tf: the fixed joints once, latched; the revolute ones per skeleton.
  // Composed from the root they give every segment its recorded pose.
  std::map<std::string, std::pair<std::string, Pose>> fixed;
  for (const auto& r : csv_rows(ros_dir + "/tf_static.csv")) fixed[r[2]] = {r[1], pose_of(r, 3, 1e3, false)};
  size_t n_fixed = 0;
  for (const auto& j : model.joints) n_fixed += !j.revolute;
  ASSERT_EQ(fixed.size(), n_fixed);
  std::map<std::string, std::map<std::string, std::pair<std::string, Pose>>> moving;  // t -> child -> (parent, pose)
  for (const auto& r : csv_rows(ros_dir + "/tf.csv"))
    moving[t_key(std::stod(r[0]) * 1e-9)][r[2]] = {r[1], pose_of(r, 3, 1e3, false)};
  EXPECT_EQ(moving.size(), want.size()) << "one tf message per skeleton";
  double tf_mm = 0, tf_deg = 0;
  for (const auto& [t, joints] : moving) {
    ASSERT_TRUE(want.count(t)) << "a tf at " << t << " s, of no skeleton";
    std::map<std::string, Pose> world{{model.links.front(), Pose{}}};
    std::function<Pose(const std::string&)> place = [&](const std::string& link) -> Pose {
      auto w = world.find(link);
      if (w != world.end()) return w->second;
      auto m = joints.find(link);
      const auto& [parent, p] = m != joints.end() ? m->second : fixed.at(link);
      return world[link] = place(parent) * p;
    };
    for (const auto& l : model.links) place(l);
    const auto [mm, deg] = worst(world, want.at(t));
    tf_mm = std::max(tf_mm, mm), tf_deg = std::max(tf_deg, deg);
  }
  // The recorder writes 0.001 mm and 1e-6 of a quaternion.
  EXPECT_LT(tf_mm, 2e-3);
  EXPECT_LT(tf_deg, 3e-4);

  // joint_states: radians per joint and axis; through the robot model they
  // give the recorded skeleton, and they are the live angles of that frame.
  std::map<std::string, std::map<std::string, double>> states;  // t -> name -> rad
  for (const auto& r : csv_rows(ros_dir + "/joint_states.csv")) states[t_key(std::stod(r[0]) * 1e-9)][r[1]] = std::stod(r[2]);
  EXPECT_EQ(states.size(), want.size()) << "one joint state per skeleton";
  // Per joint, its live angles by time.
  std::map<std::string, std::map<double, AngleRow>> live;
  for (const auto& a : read_angles(dir + "/live_angles.csv")) live[a.joint][a.t_s] = a;
  // A skeleton holds each joint's reading nearest its time, which is that
  // frame's unless the joint's came later than the body model's wait: the
  // joint state's angles must be those of one of the joint's live rows at
  // or up to 0.5 s before its stamp, as the recorder wrote them (1e-4°).
  auto from_live = [&](const std::string& joint, double t_s, const Angles& a, bool dof2) {
    const auto& rows = live[joint];
    for (auto it = rows.upper_bound(t_s + 1e-7); it != rows.begin();) {
      --it;
      if (it->first < t_s - 0.5) break;
      if (std::abs(it->second.theta_deg - a.theta_deg) < 2e-4 &&
          (!dof2 || std::abs(*it->second.phi_deg - a.phi_deg) < 2e-4))
        return std::abs(it->first - t_s) < 1e-7 ? 1 : 2;
    }
    return 0;
  };
  double js_mm = 0, js_deg = 0;
  size_t same_frame = 0, earlier = 0, entries = 0, partial = 0;
  for (const auto& [t, names] : states) {
    ASSERT_TRUE(want.count(t)) << t;
    std::map<std::string, Angles> angles;
    for (const auto& j : rig.joints) {
      auto th = names.find(ros2::angle_name(j.id, false));
      if (th == names.end()) continue;
      Angles a{rad2deg(th->second), 0.0};
      if (j.dof == 2) {
        ASSERT_TRUE(names.count(ros2::angle_name(j.id, true))) << j.id;
        a.phi_deg = rad2deg(names.at(ros2::angle_name(j.id, true)));
      }
      angles[j.id] = a;
      ++entries;
      const int found = from_live(j.id, std::stod(t), a, j.dof == 2);
      ASSERT_NE(found, 0) << j.id << " at " << t << " s: angles of no live row";
      (found == 1 ? same_frame : earlier) += 1;
    }
    // A joint without a reading yet is left out, and the skeleton holds its
    // zero pose: the poses below check that too.
    partial += angles.size() < rig.joints.size();
    const auto [mm, deg] = worst(model.link_poses(angles), want.at(t));
    js_mm = std::max(js_mm, mm), js_deg = std::max(js_deg, deg);
  }
  EXPECT_LT(js_mm, 2e-3);
  EXPECT_LT(js_deg, 3e-4);
  EXPECT_LT(partial, 50u) << "joints without a reading past the first second";
  std::printf("%s: %zu joint states, %zu tf; tf worst %.2g mm %.2g deg, joint states worst %.2g mm %.2g deg; "
              "of %zu angles %zu of the skeleton's frame, %zu of an earlier one; %zu joint states without every joint\n",
              what.c_str(), states.size(), moving.size(), tf_mm, tf_deg, js_mm, js_deg, entries, same_frame, earlier, partial);

  // The URDF on rt/robot_description is `magdot export --format urdf`'s,
  // and passes urdfdom's own parser.
  const RunResult urdf = run_magdot({"export", "--format", "urdf", "--rig", source_path("config/rigs/body.yaml"),
                                     "--out", out + "/body.urdf"});
  ASSERT_EQ(urdf.exit_code, 0) << urdf.err;
  EXPECT_EQ(read_file(ros_dir + "/robot_description.urdf"), read_file(out + "/body.urdf"));
  const RunResult check = sh("check_urdf " + ros_dir + "/robot_description.urdf");
  ASSERT_EQ(check.exit_code, 0) << check.out << check.err;
  EXPECT_NE(check.out.find("robot name is: body"), std::string::npos) << check.out;
  EXPECT_NE(check.out.find("root Link: pelvis has 3 child(ren)"), std::string::npos) << check.out;
  EXPECT_NE(check.out.find("Successfully Parsed XML"), std::string::npos) << check.out;
}

TEST(Ros2, TheLiveBodyOnRos2TopicsGivesTheRecordedSkeleton) {
  const std::string out = scratch_dir("ros2_body"), peer_dir = out + "/ros2";
  std::filesystem::create_directories(peer_dir);
  ::setenv("CYCLONEDDS_URI", kCycloneLoopback, 1);
  ASSERT_NE(std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE"), nullptr) << "run by ctest, with the loopback profile";
  const int domain = 60 + ::getpid() % 30;
  ::setenv("MAGDOT_DOMAIN", std::to_string(domain).c_str(), 1);
  Process peer(MAGDOT_CYCLONE_ROS2_PEER, {peer_dir, "5", "300"});
  const DemoRun demo = live_body_demo("ros2_body_demo", domain, {{"MAGDOT_ROS2", "1"}, {"MAGDOT_ROS2_READERS", "1"}});
  ASSERT_EQ(demo.run.exit_code, 0) << demo.run.out << demo.run.err;
  const RunResult p = peer.finish(false, 60);
  ASSERT_EQ(p.exit_code, 0) << p.err;
  std::cerr << p.err;

  expect_ros2_of_the_skeleton("ros2", peer_dir, demo.dir, out);
}

// Raw recording rows by (t_s text, unit, sensor): bx, by, bz, temp.
std::map<std::tuple<std::string, std::string, std::string>, std::array<double, 4>> raw_rows(const std::string& path) {
  std::map<std::tuple<std::string, std::string, std::string>, std::array<double, 4>> rows;
  for (const auto& r : csv_rows(path))
    rows[{t_key(std::stod(r[0])), r[1], r[2]}] = {std::stod(r[3]), std::stod(r[4]), std::stod(r[5]), std::stod(r[6])};
  return rows;
}

TEST(Mcap, TheLiveBodyAsMcapReadsBackInFoxglovesReaders) {
  const DemoRun demo = live_body_demo("mcap_body", 30 + ::getpid() % 30, {{"MAGDOT_SPEED", "0"}, {"MAGDOT_MCAP", "1"}});
  ASSERT_EQ(demo.run.exit_code, 0) << demo.run.out << demo.run.err;
  const std::string out = scratch_dir("mcap_body_check"), dec = out + "/decoded";
  std::filesystem::create_directories(dec);
  const std::string dir = demo.dir, mcap = dir + "/live.mcap";
  ASSERT_TRUE(std::filesystem::exists(source_path("tests/js/node_modules/@mcap/core")))
      << "no tests/js/node_modules: run scripts/bootstrap.sh deps";
  const RunResult check = sh("node " + source_path("tests/js/check_mcap.mjs") + " " + mcap + " " + dec);
  std::printf("%s", check.out.c_str());
  ASSERT_EQ(check.exit_code, 0) << check.out << check.err;

  // The project's topics hold what the recorders wrote: the angles, the
  // skeleton, and the raw frames acquisition published from session.csv
  // (readings as float on the topic, the CSV to 0.001).
  const AngleMatch a = compare_angles(dec + "/angles.csv", dir + "/live_angles.csv");
  EXPECT_EQ(a.mismatch, "");
  EXPECT_EQ(a.rows, 10010u);
  EXPECT_LT(a.worst_theta_deg, 1e-4);
  const auto got = csv_rows(dec + "/skeleton.csv"), want = csv_rows(dir + "/skeleton.csv");
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i][2], want[i][2]) << i;
    for (int c : {0, 3, 4, 5, 6, 7, 8, 9}) ASSERT_NEAR(std::stod(got[i][c]), std::stod(want[i][c]), 1.5e-6) << i << "," << c;
  }
  const auto raw = raw_rows(dec + "/raw.csv"), session = raw_rows(dir + "/session.csv");
  ASSERT_EQ(raw.size(), session.size());
  double worst_uT = 0;
  for (const auto& [k, v] : session) {
    auto it = raw.find(k);
    ASSERT_NE(it, raw.end()) << std::get<0>(k) << " " << std::get<1>(k) << " " << std::get<2>(k);
    for (int c = 0; c < 4; ++c) worst_uT = std::max(worst_uT, std::abs(it->second[c] - v[c]));
  }
  EXPECT_LT(worst_uT, 1e-3);

  // ROS 2's topics in the file, as a ROS 2 reader takes them on the wire.
  expect_ros2_of_the_skeleton("mcap", dec, dir, out);

  // `magdot replay` reads the raw frames back: the angles of session.csv's
  // replay, but for the readings' float rounding on the topic.
  const std::string rig = source_path("config/rigs/body.yaml");
  for (const auto& [in, to] : {std::pair{mcap, out + "/replay_mcap.csv"}, {dir + "/session.csv", out + "/replay_csv.csv"}}) {
    const RunResult r = run_magdot({"replay", "--rig", rig, "--cal", dir + "/cal.yaml", "--input", in, "--out", to});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const AngleMatch rep = compare_angles(out + "/replay_mcap.csv", out + "/replay_csv.csv");
  EXPECT_EQ(rep.mismatch, "");
  EXPECT_EQ(rep.rows, 10010u);
  EXPECT_LT(rep.worst_theta_deg, 0.005);
  std::printf("mcap: replay of the file against the recording's: %zu rows, worst %.2g deg; raw readings worst %.2g uT\n",
              rep.rows, rep.worst_theta_deg, worst_uT);

  // magdot-acquisition publishes the file's raw frames as it does a recording's.
  Process echo(MAGDOT_BIN, {"echo", "magdot/raw", "--count", "20020", "--timeout", "120", "--out", out + "/again.csv"});
  const RunResult acq = Process("magdot-acquisition", {"--rig", rig, "--input", mcap, "--speed", "0", "--wait-subscribers", "1"})
                            .finish(false, 120);
  ASSERT_EQ(acq.exit_code, 0) << acq.err;
  EXPECT_EQ(count_in(acq.err, "acquisition", "published"), 20020);
  ASSERT_EQ(echo.finish(false, 60).exit_code, 0);
  const auto again = raw_rows(out + "/again.csv");
  ASSERT_EQ(again.size(), session.size());
  double worst_again = 0;
  for (const auto& [k, v] : session)
    for (int c = 0; c < 4; ++c) worst_again = std::max(worst_again, std::abs(again.at(k)[c] - v[c]));
  EXPECT_LT(worst_again, 1e-3);
}

}  // namespace
}  // namespace magdot::test
