// Faults: a service killed (SIGKILL) mid-stream and restarted a second
// later, with the elbow replayed in real time. The stage after it counts
// what was lost while it was down, the output resumes soon after the
// restart, and every angle that does come equals `magdot replay`'s. Every
// participant of a run is on UDP alone (MAGDOT_TRANSPORT=udp), as the
// containers are; the calibration's and the body model's faults also with
// shared memory beside UDP (Fast DDS's default, docs/services.md).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include "common/results_csv.h"
#include "common/rig.h"
#include "dds/convert.h"
#include "dds/node.h"
#include "magdot_idl/magdotPubSubTypes.h"
#include "support/test_support.h"

namespace magdot::test {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

int domain() { return 180 + static_cast<int>(::getpid() % 40); }

// A short elbow session, calibrated like the main job, and its replay.
const CalibratedSession& elbow() {
  static const CalibratedSession e = elbow_sweep("faults", 9, 5, 2);
  return e;
}

template <typename Sample>
struct Arrival {
  Clock::time_point at;
  Sample sample;
};

// What one run with a fault gave: every output sample that arrived (the
// test's own reader), and each program's last lines by service ("echo" for
// the recorder after the last stage).
template <typename Sample>
struct FaultRun {
  std::vector<Arrival<Sample>> arrivals;
  Clock::time_point restarted;
  // When the restarted service was discovered: its first magdot/status.
  std::optional<Clock::time_point> rediscovered;
  int64_t restarted_wall_ns = 0;  // the restart on the status stamps' clock
  std::map<std::string, std::string> log;
  std::string recorded;  // the recorder's CSV (`magdot echo --out`)
  long reader_lost = 0;  // what the middleware told the test's own reader it lost or rejected
};

// Runs `stages` (the last first, so that nothing is published before
// someone listens; the acquisition replays `e` in real time) with a
// recorder on the last stage's output `topic`. Kills `victim` once
// `kill_after` outputs have arrived, restarts it 1 s later.
template <typename PubSub>
FaultRun<typename PubSub::type> run_with_fault(const CalibratedSession& e, const std::vector<std::string>& stages,
                                               const std::string& topic, const std::string& victim, size_t kill_after) {
  const std::string d = std::to_string(domain());
  FaultRun<typename PubSub::type> run;
  dds::Node node("test-faults", domain());
  dds::Reader<PubSub> output(node, topic);
  dds::Reader<msg::StatusPubSubType> status(node, dds::kStatusTopic, dds::Durability::kLatched);
  // Each service as deployed; a restarted acquisition resumes its stream.
  auto start = [&](const std::string& service, bool restart = false) -> std::unique_ptr<Process> {
    std::vector<std::string> args{"--rig", e.rig, "--domain", d, "--wait-subscribers", "1"};
    if (service == "calibration") args.insert(args.end(), {"--cal", e.cal});
    if (service == "acquisition") args.insert(args.end(), {"--input", e.session, "--speed", "1"});
    if (service == "acquisition" && restart) args.push_back("--resume");
    std::string program = "magdot-" + service;
    std::replace(program.begin(), program.end(), '_', '-');
    return std::make_unique<Process>(program, args);
  };
  run.recorded = scratch_dir("faults_" + victim) + "/recorded.csv";
  Process echo("magdot", {"echo", topic, "--domain", d, "--timeout", "120", "--out", run.recorded});
  std::map<std::string, std::unique_ptr<Process>> services;
  for (const auto& s : stages) services[s] = start(s);
  bool killed = false, restarted = false;
  Clock::time_point killed_at;
  const auto end = Clock::now() + std::chrono::seconds(90);
  auto idle_since = Clock::now();
  while (Clock::now() < end) {
    if (auto a = output.pop(milliseconds(50))) {
      run.arrivals.push_back({Clock::now(), *a});
      idle_since = Clock::now();
    }
    // The restarted service's first status: one stamped after the restart,
    // which the dead one cannot have sent. (Not its counts: a late reader
    // sees only the newest latched sample, and a resuming acquisition's
    // counts include the frames it passes over, so they soon exceed the
    // dead one's.)
    while (auto st = status.pop(milliseconds(0)))
      if (restarted && !run.rediscovered && st->service() == victim && st->stamp_ns() >= run.restarted_wall_ns)
        run.rediscovered = Clock::now();
    if (!killed && run.arrivals.size() >= kill_after) {
      services[victim]->signal(SIGKILL);
      services[victim]->finish(false, 10);
      killed = true;
      killed_at = Clock::now();
    }
    // The restart a second after the kill is the fault's shape, not a wait
    // for anything.
    if (killed && !restarted && Clock::now() - killed_at >= std::chrono::seconds(1)) {
      run.restarted_wall_ns = dds::wall_clock_ns();
      services[victim] = start(victim, true);
      run.restarted = Clock::now();
      restarted = true;
    }
    // Done once the session is over: the (restarted) acquisition has come
    // to its input's end and no output came for 3 s. (Not at the first
    // 3 s without output: after a kill, output may pause until the dead
    // reader's lease ends, longer than that on a loaded machine.)
    if (restarted && services.at("acquisition")->ended() && Clock::now() - idle_since > std::chrono::seconds(3)) break;
  }
  run.reader_lost = output.lost() + output.rejected();
  // The acquisition ends at its input's end; the others are stopped.
  for (auto it = stages.rbegin(); it != stages.rend(); ++it) {
    const RunResult r = services[*it]->finish(*it != "acquisition", *it == "acquisition" ? 60 : 10);
    EXPECT_EQ(r.exit_code, 0) << *it << ": " << r.err;
    run.log[*it] = r.err;
  }
  const RunResult ech = echo.finish(true, 10);
  EXPECT_EQ(ech.exit_code, 0) << ech.err;
  run.log["echo"] = ech.err;
  return run;
}

const std::vector<std::string> kElbowStages{"tracking", "calibration", "acquisition"};
const std::vector<std::string> kBodyStages{"body_model", "tracking", "calibration", "acquisition"};

using AngleRun = FaultRun<msg::JointAngles>;

// `transport`: MAGDOT_TRANSPORT for every participant of the run.
AngleRun elbow_with_fault(const std::string& victim, const std::string& transport = "udp") {
  const EnvForScope in_use("MAGDOT_TRANSPORT", transport);
  return run_with_fault<msg::JointAnglesPubSubType>(elbow(), kElbowStages, dds::kJointAnglesTopic, victim, 150);
}

// An angle by its joint and its frame's stamp to the µs (the CSVs' own
// precision).
using AngleKey = std::pair<std::string, long long>;
AngleKey key_of(const AngleRow& r) { return {r.joint, dds::to_stamp_ns(r.t_s) / 1000}; }

// What came equals replay at the same stamps; returns how many of replay's
// angles never came.
long check_against_replay(const AngleRun& run) {
  std::map<AngleKey, double> want;
  for (const auto& r : read_angles(elbow().replay)) want[key_of(r)] = r.theta_deg;
  long matched = 0;
  double worst = 0;
  for (const auto& a : run.arrivals) {
    const auto it = want.find({a.sample.joint().to_string(), a.sample.stamp_ns() / 1000});
    if (it == want.end()) continue;
    ++matched;
    worst = std::max(worst, std::abs(it->second - a.sample.theta_deg()));
  }
  // A restarted tracker starts cold: its first few solves may differ from a
  // warm one's by more than float rounding, never by more than noise.
  EXPECT_EQ(matched, static_cast<long>(run.arrivals.size()));
  EXPECT_LT(worst, 0.5);
  return static_cast<long>(want.size()) - matched;
}

// The first output after a restart comes within 1 s of its discovery
// (issue 8). Measured 0.01-0.42 s over 78 runs of the six faults
// (2026-12-24: 48 alone, 30 beside two busy loops). A lost first endpoint
// announcement between two services would be repaired only at Fast DDS's
// endpoint-discovery heartbeat, a fixed 1 s (EDPSimple's
// edp_heartbeat_period): that was seen (1.22-1.87 s) while every start
// still paused 250 ms after matching, and not since. Each test prints its
// figure.
constexpr double kResumeHolds_s = 1.0;

// Seconds from the restarted service's discovery to the first output after it.
template <typename Sample>
double resume_s(const FaultRun<Sample>& run) {
  EXPECT_TRUE(run.rediscovered.has_value());
  const auto from = run.rediscovered.value_or(run.restarted);
  for (const auto& a : run.arrivals)
    if (a.at > from) return std::chrono::duration<double>(a.at - from).count();
  return 1e9;
}

template <typename Sample>
double discovery_s(const FaultRun<Sample>& run) {
  return std::chrono::duration<double>(run.rediscovered.value_or(run.restarted) - run.restarted).count();
}

// Calibration killed: tracking counts the frames it never got as gaps in
// the acquisition's numbers, to the frame.
void killed_calibration_is_counted(const std::string& transport) {
  const AngleRun run = elbow_with_fault("calibration", transport);
  const long published = count_in(run.log.at("acquisition"), "acquisition", "published");
  const long received = count_in(run.log.at("tracking"), "tracking", "received");
  const long gap = count_in(run.log.at("tracking"), "tracking", "lost.gap");
  EXPECT_GT(gap, 0) << run.log.at("tracking");
  EXPECT_EQ(received + gap, published) << run.log.at("tracking") << run.log.at("acquisition");
  const long missing = check_against_replay(run);
  // Each frame pair lost is one angle lost: half the frames, ±1 per unit.
  EXPECT_NEAR(missing, gap / 2, 2) << run.log.at("tracking");
  const double resumed = resume_s(run);
  std::printf("calibration killed: %ld frames lost, counted by tracking as %ld; discovered %.2f s after the restart, "
              "output resumed %.2f s after that\n",
              published - received, gap, discovery_s(run), resumed);
  EXPECT_LT(resumed, kResumeHolds_s);
  EXPECT_EQ(count_in(run.log.at("tracking"), "tracking", "unaccounted"), 0) << run.log.at("tracking");
}

TEST(Faults, KilledCalibrationIsCountedByTracking) { killed_calibration_is_counted("udp"); }

// With shared memory (the suite's profile, Fast DDS's default): the
// restarted calibration starts past the port its predecessor left, as the
// body model below.
TEST(Faults, KilledCalibrationOverSharedMemoryIsCountedByTracking) {
  const SharedMemoryLeftovers leftovers;
  killed_calibration_is_counted("");
}

// Acquisition killed: the restarted one continues its stream after the last
// frames that reached calibration (the same session, the next numbers), so
// no frame is lost, only late; any gap would be counted by calibration.
TEST(Faults, KilledAcquisitionContinuesItsStream) {
  const AngleRun run = elbow_with_fault("acquisition");
  EXPECT_NE(run.log.at("acquisition").find("continuing session"), std::string::npos) << "[" << run.log.at("acquisition") << "]";
  const long missing = check_against_replay(run);
  const long gap = count_in(run.log.at("calibration"), "calibration", "lost.gap");
  // Continued, not replayed from the start: no angle comes twice.
  std::set<std::pair<std::string, int64_t>> seen;
  for (const auto& a : run.arrivals) seen.insert({a.sample.joint().to_string(), a.sample.stamp_ns()});
  EXPECT_EQ(seen.size(), run.arrivals.size());
  // Each frame pair lost is one angle lost: half the frames, ±1 per unit.
  EXPECT_NEAR(missing, gap / 2, 2) << run.log.at("calibration") << run.log.at("tracking");
  EXPECT_LE(missing, 2) << run.log.at("calibration") << run.log.at("tracking");
  const double resumed = resume_s(run);
  std::printf("acquisition killed: %ld angles missing, calibration counted %ld frames lost; discovered %.2f s after the "
              "restart, output resumed %.2f s after that\n",
              missing, gap, discovery_s(run), resumed);
  // A resuming acquisition first needs two matches with calibration (its
  // positions, its reader), each of which a lost announcement would hold
  // to the 1 s repair above.
  EXPECT_LT(resumed, kResumeHolds_s);
  EXPECT_EQ(count_in(run.log.at("calibration"), "calibration", "unaccounted"), 0) << run.log.at("calibration");
  EXPECT_EQ(count_in(run.log.at("tracking"), "tracking", "unaccounted"), 0) << run.log.at("tracking");
}

// Tracking killed: the angles it never made are the replay's angles that
// did not come; the restarted tracker counts where it joined.
TEST(Faults, KilledTrackingRejoinsMidStream) {
  const AngleRun run = elbow_with_fault("tracking");
  const long missing = check_against_replay(run);
  EXPECT_GT(missing, 10);
  // The recorder after tracking counts them by their frames' numbers, less
  // the frames that gave no angle in an undisturbed run, against what the
  // recorder itself wrote: two readers may lose different samples of the
  // dead writer's last burst (a reader with a hole in it that the dead
  // writer never repaired loses what it held after the hole).
  std::set<AngleKey> recorded;
  for (const auto& r : read_angles(run.recorded)) recorded.insert(key_of(r));
  long recorded_missing = 0;
  for (const auto& r : read_angles(elbow().replay)) recorded_missing += !recorded.count(key_of(r));
  const long counted = count_in(run.log.at("echo"), "echo", "missing");
  EXPECT_NEAR(counted - count_in(run.log.at("tracking"), "tracking", "lost.unpaired") -
                  count_in(run.log.at("tracking"), "tracking", "lost.unsolved"),
              recorded_missing, 2)
      << run.log.at("echo") << run.log.at("tracking");
  const double resumed = resume_s(run);
  std::printf("tracking killed: %ld angles missing at the recorder (%ld at the test's reader), counted by the recorder "
              "as %ld; discovered %.2f s after the restart, output resumed %.2f s after that\n",
              recorded_missing, missing, counted, discovery_s(run), resumed);
  EXPECT_LT(resumed, kResumeHolds_s);
  EXPECT_EQ(count_in(run.log.at("tracking"), "tracking", "unaccounted"), 0) << run.log.at("tracking");
  EXPECT_EQ(count_in(run.log.at("calibration"), "calibration", "unaccounted"), 0) << run.log.at("calibration");
}

// The body of the live demo, calibrated, with its replay.
const CalibratedSession& body() {
  static const CalibratedSession b =
      simulate_and_calibrate("faults_body", "config/rigs/body.yaml", read_file(source_path("config/scenarios/body_demo.yaml")));
  return b;
}

// Body model killed: one skeleton per frame of the body's first joint, so
// the recorder after it counts the skeletons it never got by their
// numbers; each skeleton that came holds every joint at its own time, with
// the angles `magdot replay` gives there. Every participant of the run uses
// the transports MAGDOT_TRANSPORT=`transport` gives.
void killed_body_model_is_counted(const std::string& transport) {
  const EnvForScope in_use("MAGDOT_TRANSPORT", transport);
  const CalibratedSession& b = body();
  const auto run = run_with_fault<msg::SkeletonPubSubType>(b, kBodyStages, dds::kSkeletonTopic, "body_model", 300);
  const std::string pacing = load_rig(b.rig).joints.front().id;
  std::map<std::pair<std::string, long long>, std::pair<double, double>> want;
  std::set<long long> pacing_frames;  // µs
  for (const auto& r : read_angles(b.replay)) {
    const long long us = dds::to_stamp_ns(r.t_s) / 1000;
    want[{r.joint, us}] = {r.theta_deg, r.phi_deg.value_or(0.0)};
    if (r.joint == pacing) pacing_frames.insert(us);
  }
  std::set<long long> got;
  double worst = 0;
  long partial = 0;
  for (const auto& a : run.arrivals) {
    const long long us = a.sample.stamp_ns() / 1000;
    EXPECT_TRUE(pacing_frames.count(us)) << "a skeleton at " << us << " µs, not a frame of " << pacing;
    EXPECT_TRUE(got.insert(us).second) << "two skeletons at " << us << " µs";
    ASSERT_EQ(a.sample.joints().size(), 10u);
    bool whole = true;
    for (const auto& j : a.sample.joints()) {
      // No reading yet (a restarted body model's first skeletons): zero pose, NaN angles.
      if (std::isnan(j.theta_deg())) {
        whole = false;
        continue;
      }
      const auto it = want.find({j.joint().to_string(), j.stamp_ns() / 1000});
      ASSERT_NE(it, want.end()) << j.joint().to_string() << " at " << j.stamp_ns();
      whole &= j.stamp_ns() / 1000 == us;
      worst = std::max(worst, std::abs(it->second.first - j.theta_deg()));
      if (j.dof() == 2) worst = std::max(worst, std::abs(it->second.second - j.phi_deg()));
    }
    // A joint not at the skeleton's own frame: its reading came later than
    // --max-wait (tracking holds its last reorder window until the stream
    // has been idle for 0.5 s; a loaded machine may stall a burst).
    partial += !whole;
  }
  std::printf("%ld of %zu skeletons with a joint not at their frame\n", partial, run.arrivals.size());
  EXPECT_LE(partial, static_cast<long>(run.arrivals.size() / 50) + 2);
  // A restarted tracker's first solves may differ by noise, not more; the
  // body model only carries the angles.
  EXPECT_LT(worst, 0.5);
  ASSERT_FALSE(got.empty());
  // The skeletons an undisturbed run makes (one per frame with an angle of
  // the pacing joint) that never came, within the span a reader saw. The
  // recorder's count by numbers (which also counts the frames that gave
  // the pacing joint no angle) against what the recorder itself wrote: two
  // readers may lose different samples of the dead writer's last burst.
  // The pacing joint's frame within 100 µs of `us`, if it has one.
  auto pacing_frame_at = [&](long long us) -> std::optional<long long> {
    const auto near = pacing_frames.lower_bound(us - 100);
    if (near != pacing_frames.end() && *near <= us + 100) return *near;
    return std::nullopt;
  };
  auto missing_in = [&](const std::set<long long>& seen, long& no_angle) {
    long missing = 0;
    no_angle = 0;
    const long frames = std::lround((*seen.rbegin() - *seen.begin()) * 50e-6) + 1;  // 50 Hz
    for (long k = 0; k < frames; ++k) {
      const auto frame = pacing_frame_at(*seen.begin() + std::llround(k * 20000.0));
      if (!frame)
        ++no_angle;
      else if (!seen.count(*frame))
        ++missing;
    }
    return missing;
  };
  std::set<long long> recorded;
  for (const auto& row : csv_rows(run.recorded))  // as the replay's frame times: the CSV rounds to the µs
    if (const auto frame = pacing_frame_at(std::llround(std::stod(row.at(0)) * 1e6))) recorded.insert(*frame);
  ASSERT_FALSE(recorded.empty());
  long no_angle = 0, recorded_no_angle = 0;
  const long missing = missing_in(got, no_angle);
  const long recorded_missing = missing_in(recorded, recorded_no_angle);
  const long counted = count_in(run.log.at("echo"), "echo", "missing");
  EXPECT_GT(missing, 10);
  EXPECT_NEAR(counted - recorded_no_angle, recorded_missing, 1) << run.log.at("echo");
  const double resumed = resume_s(run);
  std::printf("body model killed: %ld skeletons missing at the recorder (%ld at the test's reader, which was told of "
              "%ld lost), counted by the recorder as %ld (less %ld frames without an angle of %s); discovered %.2f s "
              "after the restart, output resumed %.2f s after that\n",
              recorded_missing, missing, run.reader_lost, counted, recorded_no_angle, pacing.c_str(), discovery_s(run),
              resumed);
  EXPECT_LT(resumed, kResumeHolds_s) << run.log.at("tracking") << run.log.at("body_model");
  for (const char* s : {"tracking", "calibration", "body_model"})
    EXPECT_EQ(count_in(run.log.at(s), s, "unaccounted"), 0) << run.log.at(s);
}

// Over UDP alone.
TEST(Faults, KilledBodyModelIsCountedByItsSkeletonsNumbers) { killed_body_model_is_counted("udp"); }

// With shared memory (the suite's profile, Fast DDS's default). Fast DDS
// 2.9 alone starts the restarted body model on its predecessor's port:
// in about one run in six it found that port dead and made it anew while
// tracking, whose watchdog had taken it for dead too, had already made it
// anew on its own and went on writing into that one, which no one read;
// the new body model got nothing, ever. A node now starts past the ports a
// dead process left (node.cpp, choose_participant_index;
// Dds.AParticipantMadeAfterACrashTakesNoPortTheDeadOneLeft).
TEST(Faults, KilledBodyModelOverSharedMemoryIsCountedByItsSkeletonsNumbers) {
  const SharedMemoryLeftovers leftovers;
  killed_body_model_is_counted("");
}

}  // namespace
}  // namespace magdot::test
