// The DDS helper with real Fast DDS participants on this host: topics carry
// every sample of a stream in order, late joiners get the latched
// calibration, and conversions refuse what does not fit the rig.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>

#include "common/error.h"
#include "common/rig.h"
#include "dds/convert.h"
#include "dds/node.h"
#include "dds/status.h"
#include "magdot_idl/magdotPubSubTypes.h"

namespace magdot::dds {
namespace {

using std::chrono::milliseconds;

// A domain of its own per test process, so parallel test runs do not meet.
int test_domain() { return 100 + static_cast<int>(::getpid() % 100); }

TEST(Dds, LatchedCalibrationReachesALateJoiner) {
  Node a("test-a", test_domain());
  Writer<msg::CalibrationDocPubSubType> w(a, kCalibrationTopic, Durability::kLatched);
  msg::CalibrationDoc doc;
  doc.rig("elbow");
  doc.source("cal.yaml");
  doc.yaml(std::string(20000, 'x'));  // larger than one small buffer
  ASSERT_TRUE(w.write(doc));
  Node b("test-b", test_domain());
  Reader<msg::CalibrationDocPubSubType> r(b, kCalibrationTopic, Durability::kLatched);
  const auto got = r.pop(milliseconds(10000));
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->yaml().size(), 20000u);
  EXPECT_EQ(got->source(), "cal.yaml");
}

TEST(Dds, StreamDeliversEverySampleInOrder) {
  Node a("test-a", test_domain()), b("test-b", test_domain());
  Writer<msg::UnitFramePubSubType> w(a, kRawTopic);
  Reader<msg::UnitFramePubSubType> r(b, kRawTopic);
  ASSERT_TRUE(w.wait_for_readers(1, milliseconds(10000)));
  constexpr int kN = 3000;
  for (int i = 0; i < kN; ++i) {
    msg::UnitFrame f;
    f.unit(i % 2 ? "elbow_d" : "elbow_p");
    f.seq(i);
    f.readings().resize(10);
    ASSERT_TRUE(w.write(f));
  }
  for (int i = 0; i < kN; ++i) {
    const auto f = r.pop(milliseconds(10000));
    ASSERT_TRUE(f.has_value()) << "sample " << i;
    EXPECT_EQ(f->seq(), static_cast<uint64_t>(i));
  }
  EXPECT_EQ(r.received(), kN);
  EXPECT_EQ(r.lost(), 0);
}

TEST(SequenceGaps, CountsWhatNeverCameNotWhatCameLate) {
  SequenceGaps g;
  for (unsigned long long s : {0, 1, 3, 2, 4, 7}) g.feed("a", s);  // 2 late, 5 and 6 missing
  g.feed("b", 10);
  EXPECT_EQ(g.missing(), 2u);
  EXPECT_EQ(g.reordered(), 1u);
  g.feed("a", 0);  // the source started again
  g.feed("a", 1);
  EXPECT_EQ(g.missing(), 2u);
}

const char* kRig = R"(units:
  - id: a
    sensors_mm: [[0, 0, 0], [10, 0, 0]]
    magnet: {position_mm: [0, 0, 5], moment_dir: [0, 0, 1], moment_Am2: 0.2}
joints: []
)";

TEST(DdsConvert, FrameRoundTripsThroughTheCalibratedTopic) {
  const Rig rig = parse_rig(kRig, "rig.yaml");
  UnitFrame f;
  f.unit = "a";
  f.t_s = 12.0625;
  f.readings = {{0, {1.5, -2.25, 3.0}, 35.5, 0.45, 0}, {1, {100.0, 0.0, -7.0}, 35.0, 0.6, 4}};
  const UnitFrame g = from_msg(calibrated_frame_msg(f, 7), rig, kCalibratedTopic);
  EXPECT_DOUBLE_EQ(g.t_s, 12.0625);
  ASSERT_EQ(g.readings.size(), 2u);
  EXPECT_EQ(g.readings[1].clipped_axes, 4);
  EXPECT_FLOAT_EQ(static_cast<float>(g.readings[0].sigma_uT), 0.45f);
  EXPECT_DOUBLE_EQ(g.readings[0].b_uT.y(), -2.25);
}

TEST(DdsConvert, RefusesWhatTheRigDoesNotHave) {
  const Rig rig = parse_rig(kRig, "rig.yaml");
  msg::UnitFrame m;
  m.unit("nobody");
  m.readings().resize(1);
  EXPECT_THROW(from_msg(m, rig, kRawTopic), Error);
  m.unit("a");
  m.readings()[0].sensor(2);
  try {
    from_msg(m, rig, kRawTopic);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
  }
  m.readings().resize(2);
  m.readings()[0].sensor(1);
  m.readings()[1].sensor(1);
  EXPECT_THROW(from_msg(m, rig, kRawTopic), Error);
  m.readings().clear();
  EXPECT_THROW(from_msg(m, rig, kRawTopic), Error);
}

}  // namespace
}  // namespace magdot::dds
