// The services' classes driven in-process, over real Fast DDS participants:
// a test participant injects frames (well-formed and bad) and reads what
// the service publishes; each bad frame must be refused and counted under
// its field, the good ones must go through, and every sample must end in
// one bucket.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>

#include <yaml-cpp/yaml.h>

#include "acquisition/sim/scenario.h"
#include "acquisition/sim/simulator.h"
#include "body_model/node/body_model_service.h"
#include "calibration/node/calibration_service.h"
#include "calibration/frame_corrector.h"
#include "common/rig.h"
#include "dds/convert.h"
#include "dds/node.h"
#include "support/test_support.h"
#include "tracking/node/tracking_service.h"

namespace magdot {
namespace {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

int test_domain() { return 60 + static_cast<int>(::getpid() % 40); }

const Rig& elbow_rig() {
  static const Rig rig = load_rig(test::source_path("config/rigs/elbow.yaml"));
  return rig;
}

// Steps `s` until `done` holds; false after 30 s.
bool step_until(dds::ServiceNode& s, const std::function<bool()>& done) {
  const auto end = Clock::now() + std::chrono::seconds(30);
  while (!done()) {
    if (Clock::now() > end) return false;
    s.step(milliseconds(20));
  }
  return true;
}

msg::UnitFrame good_frame(const std::string& unit, uint64_t session, uint64_t seq, double t_s) {
  msg::UnitFrame m;
  m.unit(unit);
  m.session(session);
  m.seq(seq);
  m.stamp_ns(dds::to_stamp_ns(t_s));
  for (uint16_t i = 0; i < 10; ++i) {
    msg::SensorReading r;
    r.sensor(i);
    r.bx_uT(20.0f);
    r.by_uT(5.0f);
    r.bz_uT(-40.0f);
    r.temp_C(35.0f);
    m.readings().push_back(r);
  }
  return m;
}

// The bad-frame matrix of docs/services.md: each row one kind of bad frame
// sent between good ones, and the field it must be refused under.
struct BadFrame {
  const char* what;
  const char* field;
  std::function<void(msg::UnitFrame&)> spoil;
};

TEST(CalibrationService, RefusesAndCountsEveryBadFrame) {
  const Rig& rig = elbow_rig();
  calibration::CalibrationService service(rig, "", test_domain());
  dds::Node peer("test-peer", test_domain());
  dds::Writer<msg::UnitFramePubSubType> raw(peer, dds::kRawTopic);
  dds::Reader<msg::UnitFramePubSubType> calibrated(peer, dds::kCalibratedTopic);
  ASSERT_TRUE(raw.wait_for_readers(1, milliseconds(20000)));
  ASSERT_TRUE(service.output().wait_for_readers(1, milliseconds(20000)));

  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<BadFrame> matrix = {
      {"a NaN field", "readings", [&](msg::UnitFrame& m) { m.readings()[3].by_uT(nan); }},
      {"an infinite temperature", "readings",
       [](msg::UnitFrame& m) { m.readings()[0].temp_C(std::numeric_limits<float>::infinity()); }},
      {"an unknown unit", "unit", [](msg::UnitFrame& m) { m.unit("nobody"); }},
      {"a sensor out of range", "sensor", [](msg::UnitFrame& m) { m.readings()[9].sensor(10); }},
      {"a repeated sensor", "sensor", [](msg::UnitFrame& m) { m.readings()[9].sensor(0); }},
      {"1 of 10 readings", "readings", [](msg::UnitFrame& m) { m.readings().resize(1); }},
      {"no readings", "readings", [](msg::UnitFrame& m) { m.readings().clear(); }},
      {"32 readings", "readings", [](msg::UnitFrame& m) { m.readings().resize(32); }},
      {"seq jumping by 10^9", "seq", [](msg::UnitFrame& m) { m.seq(m.seq() + 1'000'000'000ull); }},
      {"seq near 2^64", "seq", [](msg::UnitFrame& m) { m.seq(~0ull - 3); }},
  };
  const uint64_t session = 42;
  uint64_t seq = 0;
  double t = 0;
  long sent_good = 0;
  auto send_good = [&] {
    msg::UnitFrame m = good_frame("elbow_p", session, seq++, t += 0.02);
    ASSERT_TRUE(raw.write(m));
    ++sent_good;
  };
  for (int i = 0; i < 5; ++i) send_good();
  for (const auto& bad : matrix) {
    // A bad frame takes its unit's next number only where the number itself
    // is the fault; otherwise it is a frame that came, and is refused.
    msg::UnitFrame m = good_frame("elbow_p", session, seq, t += 0.02);
    bad.spoil(m);
    if (std::string(bad.field) != "seq" && std::string(bad.field) != "unit") ++seq;
    ASSERT_TRUE(raw.write(m)) << bad.what;
    send_good();
  }
  // Time going back is no fault of the frame: it passes, in the order sent.
  {
    msg::UnitFrame m = good_frame("elbow_p", session, seq++, t - 1.0);
    ASSERT_TRUE(raw.write(m));
    ++sent_good;
  }
  const long sent = sent_good + static_cast<long>(matrix.size());
  ASSERT_TRUE(step_until(service, [&] { return service.counters().received >= static_cast<dds::Count>(sent); }))
      << dds::format_counters("calibration", service.counters());
  service.stop(milliseconds(5000));
  const dds::Counters& c = service.counters();
  EXPECT_EQ(c.received, static_cast<dds::Count>(sent));
  EXPECT_EQ(c.published, static_cast<dds::Count>(sent_good));
  EXPECT_EQ(c.refused(), matrix.size());
  EXPECT_EQ(c.refused_by.at("readings"), 5u);
  EXPECT_EQ(c.refused_by.at("sensor"), 2u);
  EXPECT_EQ(c.refused_by.at("unit"), 1u);
  EXPECT_EQ(c.refused_by.at("seq"), 2u);
  EXPECT_EQ(c.lost(), 0u) << dds::format_counters("calibration", c);  // no gap: every number came
  EXPECT_EQ(c.unaccounted(), 0);
  // What went out is every good frame, in order, with its session and number.
  long got = 0;
  uint64_t last_seq = 0;
  while (auto m = calibrated.pop(milliseconds(got < sent_good ? 10000 : 0))) {
    EXPECT_EQ(m->session(), session);
    if (got > 0) {
      EXPECT_GT(m->seq(), last_seq);
    }
    last_seq = m->seq();
    EXPECT_EQ(m->readings().size(), 10u);
    ++got;
  }
  EXPECT_EQ(got, sent_good);
}

// Frames of a simulated scenario, calibrated (no calibration file: σ set).
std::vector<UnitFrame> simulated_frames(const Rig& rig, const std::string& scenario) {
  const sim::Scenario sc = sim::parse_scenario(YAML::Load(scenario), "test", rig);
  struct Keep : sim::SimulationSink {
    std::vector<UnitFrame> frames;
    void frame(const UnitFrame& f) override { frames.push_back(f); }
  } keep;
  sim::Simulator(rig, sc).run_session(keep);
  const calibration::FrameCorrector corrector(rig, nullptr);
  for (auto& f : keep.frames) corrector.apply(f);
  return keep.frames;
}

// Frames of the simulated elbow.
std::vector<UnitFrame> elbow_frames(double seconds) {
  return simulated_frames(elbow_rig(), "seed: 3\nrate_hz: 50\nduration_s: " + std::to_string(seconds) +
                                           "\nmotions: {elbow: [{sweep: {from_deg: 10, to_deg: 100, period_s: 4}}]}\n");
}

// A tracking service of `rig`, and a peer that gives it the rig's
// calibration document (none: uncorrected frames) and writes it calibrated
// frames.
struct FedTracking {
  FedTracking(const Rig& rig, double reorder_window_s)
      : rig(rig),
        service(rig, options(reorder_window_s), test_domain()),
        peer("test-peer", test_domain()),
        doc_out(peer, dds::kCalibrationTopic, dds::Durability::kLatched),
        out(peer, dds::kCalibratedTopic) {}
  // Whether the service took the document and the peer's frames reach it.
  bool started() {
    msg::CalibrationDoc doc;
    doc.rig(dds::rig_name(rig));
    return doc_out.write(doc) && step_until(service, [&] { return service.calibrated(); }) &&
           out.wait_for_readers(1, milliseconds(20000));
  }
  static tracking::TrackingServiceOptions options(double reorder_window_s) {
    tracking::TrackingServiceOptions o;
    o.reorder_window_s = reorder_window_s;
    return o;
  }
  const Rig& rig;
  tracking::TrackingService service;
  dds::Node peer;
  dds::Writer<msg::CalibrationDocPubSubType> doc_out;
  dds::Writer<msg::UnitFramePubSubType> out;
};

// A joint waits for its own units' frames only: with one unit of the body
// gone quiet, the other joints' angles keep coming while the frames do
// (with one time order for all units, they waited for the quiet unit until
// thousands of frames were held).
TEST(TrackingService, AQuietUnitHoldsUpItsOwnJointOnly) {
  const Rig rig = load_rig(test::source_path("config/rigs/body.yaml"));
  FedTracking t(rig, 0.0);
  ASSERT_TRUE(t.started());
  tracking::TrackingService& service = t.service;
  dds::Writer<msg::UnitFramePubSubType>& out = t.out;

  // Two seconds at 50 Hz; the last joint's distal unit stops after 0.2 s.
  const std::vector<UnitFrame> frames = simulated_frames(
      rig, "seed: 5\nrate_hz: 50\nduration_s: 2\nmotions: {knee_l: [{gait: {style: walk, duration_s: 2}}]}\n");
  const std::string quiet = rig.joints.back().distal;
  std::map<std::string, uint64_t> seq;
  dds::Count sent = 0;
  for (const auto& f : frames) {
    if (f.unit == quiet && f.t_s > 0.2) continue;
    msg::UnitFrame m = dds::calibrated_frame_msg(f, 1, seq[f.unit]++);
    ASSERT_TRUE(out.write(m));
    ++sent;
  }
  // Every other joint's angle of every frame but its last, before any stop
  // or pause: 99 a joint.
  const dds::Count others = 99 * (rig.joints.size() - 1);
  ASSERT_LT(sent, 4096u);  // fewer than the frames the service holds at most
  EXPECT_TRUE(step_until(service, [&] { return service.counters().published >= others; }))
      << dds::format_counters("tracking", service.counters());
  service.stop(milliseconds(5000));
  EXPECT_EQ(service.counters().unaccounted(), 0) << dds::format_counters("tracking", service.counters());
}

// A stop ends within its deadline when the angles' only reader takes no
// more (a killed body model, until its lease ends): the held frames' angles
// that cannot go out are given up and counted, not waited for one by one
// (which took minutes, and made a stopped tracking service look hung).
TEST(TrackingService, AStopWithAReaderThatTakesNothingEndsByItsDeadline) {
  const Rig& rig = elbow_rig();
  FedTracking t(rig, 1000.0);  // every frame held until the stop
  // A reader that never takes: once its history is full it acknowledges nothing.
  namespace fdds = eprosima::fastdds::dds;
  fdds::DataReaderQos q = dds::Node::reader_qos(dds::Durability::kStream);
  q.resource_limits().max_instances = 1;
  q.resource_limits().max_samples = q.resource_limits().max_samples_per_instance = 8;
  fdds::DataReader* stuck = t.peer.subscriber()->create_datareader(
      t.peer.topic(dds::kJointAnglesTopic, fdds::TypeSupport(new msg::JointAnglesPubSubType())), q, nullptr);
  ASSERT_NE(stuck, nullptr);
  ASSERT_TRUE(t.started());
  ASSERT_TRUE(t.service.output().wait_for_readers(1, milliseconds(20000)));
  const std::vector<UnitFrame> frames = elbow_frames(4.0);
  std::map<std::string, uint64_t> seq;
  for (const auto& f : frames) {
    msg::UnitFrame m = dds::calibrated_frame_msg(f, 1, seq[f.unit]++);
    ASSERT_TRUE(t.out.write(m));
  }
  ASSERT_TRUE(step_until(t.service, [&] { return t.service.counters().received >= frames.size(); }));
  const dds::Count pairs = frames.size() / 2;
  ASSERT_GT(pairs, dds::kStreamDepth + 50u);  // more than the writer and the reader hold

  const milliseconds deadline(1000);
  const auto start = Clock::now();
  t.service.stop(deadline);
  const auto took = std::chrono::duration_cast<milliseconds>(Clock::now() - start);
  // The deadline, one write's slice past it, and the held pairs' solves
  // (seconds on a loaded machine); without the deadline each angle given up
  // waited its writer's patience, 2 s, so the stop took minutes.
  EXPECT_LT(took, deadline + milliseconds(8000));
  const dds::Counters& c = t.service.counters();
  EXPECT_GE(c.published, static_cast<dds::Count>(dds::kStreamDepth)) << dds::format_counters("tracking", c);
  EXPECT_GT(c.lost_after.at("unsent"), 0u) << dds::format_counters("tracking", c);
  EXPECT_EQ(c.unaccounted(), 0) << dds::format_counters("tracking", c);
  t.peer.subscriber()->delete_datareader(stuck);
}

// A restarted source (a new session, times from 0 again) is taken at once:
// its frames give angles as they come, with no wait for the old times to
// pass, and the old session's account is closed, not mixed in.
TEST(TrackingService, TakesANewSessionAtOnce) {
  const Rig& rig = elbow_rig();
  FedTracking t(rig, 0.1);
  dds::Reader<msg::JointAnglesPubSubType> angles(t.peer, dds::kJointAnglesTopic);
  ASSERT_TRUE(t.started());
  tracking::TrackingService& service = t.service;
  dds::Writer<msg::UnitFramePubSubType>& out = t.out;
  ASSERT_TRUE(service.output().wait_for_readers(1, milliseconds(20000)));

  const std::vector<UnitFrame> frames = elbow_frames(4.0);
  auto send_session = [&](uint64_t session, size_t count) {
    std::map<std::string, uint64_t> seq;
    for (size_t i = 0; i < count; ++i) {
      msg::UnitFrame m = dds::calibrated_frame_msg(frames[i], session, seq[frames[i].unit]++);
      ASSERT_TRUE(out.write(m));
    }
  };
  send_session(1, frames.size());
  const dds::Count first = frames.size();
  ASSERT_TRUE(step_until(service, [&] { return service.counters().received >= first; }));
  // Half the session again, as a restarted acquisition sends it.
  send_session(2, frames.size() / 2);
  const dds::Count all = first + frames.size() / 2;
  ASSERT_TRUE(step_until(service, [&] { return service.counters().received >= all; }));
  // The new session's angles come while its frames still come in, not
  // after the old session's times: all but the last reorder window's worth.
  const dds::Count before_stop = service.counters().published;
  EXPECT_GT(before_stop, first / 2 + frames.size() / 4 - 20) << dds::format_counters("tracking", service.counters());
  service.stop(milliseconds(5000));
  const dds::Counters& c = service.counters();
  EXPECT_EQ(c.sessions, 4u);  // two units, two sessions each
  EXPECT_EQ(c.lost_before.at("gap"), 0u);
  EXPECT_EQ(c.refused(), 0u);
  EXPECT_EQ(c.unaccounted(), 0) << dds::format_counters("tracking", c);
  // Every angle names its proximal frame: session 1's numbers, then session 2's.
  std::map<uint64_t, long> per_session;
  while (auto a = angles.pop(milliseconds(per_session[1] + per_session[2] < static_cast<long>(c.published) ? 10000 : 0)))
    ++per_session[a->session()];
  EXPECT_GT(per_session[1], static_cast<long>(first / 2) - 5);
  EXPECT_GT(per_session[2], static_cast<long>(frames.size() / 4) - 5);
}

// The body model counts the angles it never got (by their proximal
// frames' numbers), and starts afresh on a new session.
TEST(BodyModelService, CountsMissingAnglesAndTakesANewSession) {
  const Rig& rig = load_rig(test::source_path("config/rigs/body.yaml"));
  body_model::BodyModelService service(rig, {}, test_domain());
  dds::Node peer("test-peer", test_domain());
  dds::Writer<msg::JointAnglesPubSubType> out(peer, dds::kJointAnglesTopic);
  dds::Reader<msg::SkeletonPubSubType> skeletons(peer, dds::kSkeletonTopic);
  ASSERT_TRUE(out.wait_for_readers(1, milliseconds(20000)));
  ASSERT_TRUE(service.output().wait_for_readers(1, milliseconds(20000)));
  auto send = [&](uint64_t session, uint64_t seq, double t) {
    for (const auto& j : rig.joints) {
      msg::JointAngles a;
      a.joint(j.id);
      a.dof(static_cast<uint8_t>(j.dof));
      a.session(session);
      a.seq(seq);
      a.stamp_ns(dds::to_stamp_ns(t));
      a.theta_deg(10);
      a.phi_deg(j.dof == 2 ? 5 : std::nan(""));
      ASSERT_TRUE(out.write(a));
    }
  };
  const size_t n = rig.joints.size();
  for (uint64_t s = 0; s < 10; ++s)
    if (s != 4 && s != 5) send(7, s, 10 + 0.02 * s);  // two rounds never came
  send(8, 0, 0.0);                                     // a new session, back at t = 0
  send(8, 1, 0.02);
  ASSERT_TRUE(step_until(service, [&] { return service.counters().received >= 10 * n; }));
  ASSERT_TRUE(step_until(service, [&] { return service.counters().published >= 10; }));
  service.stop(milliseconds(5000));
  const dds::Counters& c = service.counters();
  EXPECT_EQ(c.lost_before.at("no angle"), 2 * n);
  EXPECT_EQ(c.consumed, 10 * n);  // the new session's readings are taken, not stale
  EXPECT_EQ(c.dropped(), 0u);
  EXPECT_EQ(c.unaccounted(), 0);
  // The last skeleton is the new session's.
  int64_t last = -1;
  while (auto s = skeletons.pop(milliseconds(last < 0 ? 10000 : 500))) last = s->stamp_ns();
  EXPECT_EQ(last, dds::to_stamp_ns(0.02));
}

}  // namespace
}  // namespace magdot
