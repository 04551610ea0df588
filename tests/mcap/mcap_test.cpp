// MCAP files: the container written and read back, refusals of broken
// files, the ros2msg schemas, and every topic's CDR decoded by Foxglove's
// own reader through its schema (tests/js/check_mcap.mjs --dump), which
// holds idl/ros2msg/ to the field layout of the IDL.
#include <gtest/gtest.h>

#include <filesystem>

#include "common/error.h"
#include "dds/cdr.h"
#include "dds/mcap_frames.h"
#include "magdot_idl/magdotPubSubTypes.h"
#include "mcap/mcap.h"
#include "mcap/ros2msg.h"
#include "sensor_msgsPubSubTypes.h"
#include "std_msgsPubSubTypes.h"
#include "support/test_support.h"
#include "tf2_msgsPubSubTypes.h"

namespace magdot::mcap {
namespace {

std::string written(const std::string& dir) {
  const std::string path = dir + "/a.mcap";
  McapWriter w(path, "ros2");
  const uint16_t s = w.add_schema("std_msgs/msg/String", "ros2msg", ros2msg_schema("std_msgs/msg/String"));
  const uint16_t a = w.add_channel(s, "/a", "cdr", {{"k", "v"}});
  const uint16_t b = w.add_channel(s, "/b", "cdr");
  w.write(a, 10, 1, std::string("one\0two", 7));
  w.write(b, 20, 2, "");
  w.write(a, 30, 3, "three");
  w.close();
  return path;
}

TEST(Mcap, WhatIsWrittenReadsBack) {
  const std::string path = written(test::scratch_dir("mcap_roundtrip"));
  McapReader r(path);
  std::vector<std::tuple<std::string, uint32_t, uint64_t, uint64_t, std::string>> got;
  EXPECT_TRUE(r.read([&](const Schema& s, const Channel& c, const Message& m) {
    EXPECT_EQ(s.name, "std_msgs/msg/String");
    EXPECT_EQ(s.encoding, "ros2msg");
    got.emplace_back(c.topic, m.sequence, m.log_time, m.publish_time, m.data);
    return true;
  }));
  EXPECT_EQ(r.profile(), "ros2");
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0], std::make_tuple(std::string("/a"), 0u, uint64_t{10}, uint64_t{1}, std::string("one\0two", 7)));
  EXPECT_EQ(got[1], std::make_tuple(std::string("/b"), 0u, uint64_t{20}, uint64_t{2}, std::string()));
  EXPECT_EQ(got[2], std::make_tuple(std::string("/a"), 1u, uint64_t{30}, uint64_t{3}, std::string("three")));
  EXPECT_EQ(r.channels().at(0).metadata.at("k"), "v");
  EXPECT_TRUE(r.read([](const Schema&, const Channel&, const Message&) { return true; })) << "after the footer: done";
}

// Every prefix of a good file is refused with a named reason, never read
// as a shorter good one, and never a crash.
TEST(Mcap, EveryTruncationIsRefusedByName) {
  const std::string dir = test::scratch_dir("mcap_truncated");
  const std::string whole = test::read_file(written(dir));
  for (size_t n = 0; n < whole.size(); ++n) {
    test::write_file(dir + "/cut.mcap", whole.substr(0, n));
    const std::string e = test::error_of([&] {
      McapReader r(dir + "/cut.mcap");
      r.read([](const Schema&, const Channel&, const Message&) { return true; });
    });
    EXPECT_NE(e.find("cut.mcap"), std::string::npos) << n << ": " << e;
  }
}

TEST(Mcap, ChunksAndStrangersAreRefusedByName) {
  const std::string dir = test::scratch_dir("mcap_bad");
  test::write_file(dir + "/csv.mcap", "t_s,unit\n");
  EXPECT_NE(test::error_of([&] { McapReader r(dir + "/csv.mcap"); }).find("not an MCAP file"), std::string::npos);
  // A chunk record (opcode 0x06) after the header.
  std::string chunked = test::read_file(written(dir)).substr(0, 8 + 9 + 18);
  chunked += std::string("\x06\x01\0\0\0\0\0\0\0\0", 10);
  test::write_file(dir + "/chunked.mcap", chunked);
  const std::string e = test::error_of([&] {
    McapReader r(dir + "/chunked.mcap");
    r.read([](const Schema&, const Channel&, const Message&) { return true; });
  });
  EXPECT_NE(e.find("chunked MCAP files are not read here"), std::string::npos) << e;
  // A file of another topic only has no raw frames to give.
  const Rig rig = load_rig(test::source_path("config/rigs/elbow.yaml"));
  const std::string f = test::error_of([&] {
    dds::McapFrameSource src(written(dir), rig);
    UnitFrame frame;
    src.next(frame);
  });
  EXPECT_NE(f.find("no channel of magdot_msgs/msg/UnitFrame"), std::string::npos) << f;
}

TEST(Ros2msg, ASchemaHoldsEachTypeItUsesOnce) {
  const std::string s = ros2msg_schema("tf2_msgs/msg/TFMessage");
  EXPECT_EQ(s.rfind("geometry_msgs/TransformStamped[] transforms\n", 0), 0u) << s;
  for (const char* t : {"MSG: geometry_msgs/TransformStamped\n", "MSG: std_msgs/Header\n", "MSG: builtin_interfaces/Time\n",
                        "MSG: geometry_msgs/Transform\n", "MSG: geometry_msgs/Vector3\n", "MSG: geometry_msgs/Quaternion\n"}) {
    const size_t at = s.find(t);
    EXPECT_NE(at, std::string::npos) << t;
    EXPECT_EQ(s.find(t, at + 1), std::string::npos) << t << " twice";
  }
  EXPECT_NE(s.find(std::string(80, '=') + "\nMSG: "), std::string::npos);
  EXPECT_NE(test::error_of([] { ros2msg_schema("magdot_msgs/msg/Nothing"); }).find("magdot_msgs/msg/Nothing"), std::string::npos);
}

// One sample of every type, values exact in float, through Foxglove's CDR
// reader: each field where the IDL puts it.
TEST(Mcap, EveryTopicsSchemaDecodesItsCdrInFoxglovesReader) {
  const std::string dir = test::scratch_dir("mcap_types"), path = dir + "/types.mcap";
  McapWriter w(path, "ros2");
  auto put = [&](const std::string& topic, const std::string& type, const std::string& cdr) {
    w.write(w.add_channel(w.add_schema(type, "ros2msg", ros2msg_schema(type)), topic, "cdr"), 1, 1, cdr);
  };
  msg::UnitFrame f;
  f.unit("elbow_p"), f.seq(7), f.stamp_ns(-5), f.session(99);
  msg::SensorReading r;
  r.sensor(3), r.bx_uT(1.5f), r.by_uT(-2.25f), r.bz_uT(4.0f), r.temp_C(30.5f), r.clipped(true), r.sigma_uT(0.125f), r.clipped_axes(5);
  f.readings().push_back(r);
  put("magdot/raw", "magdot_msgs/msg/UnitFrame", dds::to_cdr<msg::UnitFramePubSubType>(f));
  msg::MagnetPose p;
  p.observer("a"), p.target("b"), p.stamp_ns(11), p.position_mm({1, 2, 3}), p.moment_dir({0, 0, 1}), p.moment_Am2(0.25);
  p.background_uT({4, 5, 6}), p.position_cov_mm2({1, 2, 3, 4, 5, 6}), p.residual_uT(0.5), p.iterations(12), p.valid(true);
  put("magdot/magnet_pose", "magdot_msgs/msg/MagnetPose", dds::to_cdr<msg::MagnetPosePubSubType>(p));
  msg::JointAngles a;
  a.joint("elbow"), a.stamp_ns(13), a.dof(2), a.theta_deg(10.5), a.phi_deg(-20.25), a.sigma_theta_deg(0.5);
  a.sigma_phi_deg(0.75), a.quality(4), a.session(8), a.seq(9);
  put("magdot/joint_angles", "magdot_msgs/msg/JointAngles", dds::to_cdr<msg::JointAnglesPubSubType>(a));
  msg::Skeleton k;
  k.body("body"), k.stamp_ns(14), k.seq(15), k.session(16);
  msg::SegmentPose sp;
  sp.segment("pelvis"), sp.position_mm({7, 8, 9}), sp.orientation_wxyz({1, 0, 0, 0});
  k.segments().push_back(sp);
  k.joints().push_back(a);
  put("magdot/skeleton", "magdot_msgs/msg/Skeleton", dds::to_cdr<msg::SkeletonPubSubType>(k));
  msg::CalibrationDoc c;
  c.rig("elbow"), c.stamp_ns(17), c.source("cal.yaml"), c.yaml("thermal: {}");
  put("magdot/calibration", "magdot_msgs/msg/CalibrationDoc", dds::to_cdr<msg::CalibrationDocPubSubType>(c));
  msg::Status st;
  st.service("tracking"), st.stamp_ns(18), st.rate_hz(50.5), st.received(1), st.published(2), st.dropped(3), st.refused(4);
  st.lost(5), st.last_error("none"), st.consumed(6), st.stream_stamp_ns(19), st.sessions(20);
  put("magdot/status", "magdot_msgs/msg/Status", dds::to_cdr<msg::StatusPubSubType>(st));
  w.close();
  const test::RunResult d = test::sh("node " + test::source_path("tests/js/check_mcap.mjs") + " " + path + " --dump");
  ASSERT_EQ(d.exit_code, 0) << d.out << d.err;
  for (const char* want : {
           R"(magdot/raw {"unit":"elbow_p","seq":7,"stamp_ns":-5,"readings":[{"sensor":3,"bx_ut":1.5,"by_ut":-2.25,"bz_ut":4,"temp_c":30.5,"clipped":true,"sigma_ut":0.125,"clipped_axes":5}],"session":99})",
           R"(magdot/magnet_pose {"observer":"a","target":"b","stamp_ns":11,"position_mm":[1,2,3],"moment_dir":[0,0,1],"moment_am2":0.25,"background_ut":[4,5,6],"position_cov_mm2":[1,2,3,4,5,6],"residual_ut":0.5,"iterations":12,"valid":true})",
           R"(magdot/joint_angles {"joint":"elbow","stamp_ns":13,"dof":2,"theta_deg":10.5,"phi_deg":-20.25,"sigma_theta_deg":0.5,"sigma_phi_deg":0.75,"quality":4,"session":8,"seq":9})",
           R"(magdot/skeleton {"body":"body","stamp_ns":14,"seq":15,"segments":[{"segment":"pelvis","position_mm":[7,8,9],"orientation_wxyz":[1,0,0,0]}],"joints":[{"joint":"elbow")",
           R"("session":16})",
           R"(magdot/calibration {"rig":"elbow","stamp_ns":17,"source":"cal.yaml","yaml":"thermal: {}"})",
           R"(magdot/status {"service":"tracking","stamp_ns":18,"rate_hz":50.5,"received":1,"published":2,"dropped":3,"refused":4,"lost":5,"last_error":"none","consumed":6,"stream_stamp_ns":19,"sessions":20})"})
    EXPECT_NE(d.out.find(want), std::string::npos) << want << "\nin\n" << d.out;
}

}  // namespace
}  // namespace magdot::mcap
