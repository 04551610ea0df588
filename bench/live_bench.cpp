// The live pipeline end to end: the four services as processes on this
// host's loopback (tests/support/fastdds_loopback.xml), fed a simulated
// session in real time, and this program a subscriber of every topic of
// the data flow. Each sample's writer stamps it as it goes out (the DDS
// source time stamp) and this program as it arrives, all on this machine's
// clock, so per frame:
//   frame -> angle:     a joint angle's arrival here, from the later of its
//                       two units' frames going out of the acquisition;
//   frame -> skeleton:  a skeleton's arrival, from the last of all units'
//                       frames at its time going out;
// and per hop, from the samples it is made of going out to it going out:
// calibration (a raw frame to its calibrated one), tracking (a joint's two
// calibrated frames to its angles), body model (all joints' angles at a
// time to the skeleton), delivery (the skeleton to its arrival here).
// Each service's CPU time (utime + stime, /proc/PID/stat) over the steady
// part of the run, as a share of one core. The tracking service releases a
// frame once every unit has shown one at its time (--reorder-window 0).
//
// BM_LiveBody: the body rig (10 joints, 20 units) at 200 Hz for 20 s.
// BM_LiveElbow/SPEED: one elbow, an 80 s session at the array's 200 Hz
// (the simulator's limit, as the unit's) played at SPEED times real time:
// 1, 2, 4, 8 kHz, to find where the pipeline saturates: the angles that did
// not come, and the latency growing as queues fill.
// BM_LiveBodyUdp: the body over UDP alone.
// BM_LiveBodyOneCpu: the body with every service on one CPU (taskset -c).
// The subscribers here add one reader to each writer (a shared-memory copy
// each); a deployment without them saves that.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>
#include <unordered_map>

#include "common/rig.h"
#include "dds/node.h"
#include "magdot_idl/magdotPubSubTypes.h"
#include "support/test_support.h"

namespace {

namespace dds = magdot::dds;
namespace msg = magdot::msg;
namespace fdds = eprosima::fastdds::dds;
using magdot::test::Process;
using Clock = std::chrono::steady_clock;

// One sample as it went out and came: its key (unit or joint; empty for a
// skeleton), frame time, source and reception time stamps (ns).
struct Stamped {
  std::string key;
  int64_t stamp_ns, sent_ns, came_ns;
};

std::string key_of(const msg::UnitFrame& s) { return s.unit().to_string(); }
std::string key_of(const msg::JointAngles& s) { return s.joint().to_string(); }
std::string key_of(const msg::Skeleton&) { return {}; }

// A reader of one topic that keeps every sample's stamps.
template <typename PubSub>
class Recorder : private fdds::DataReaderListener {
 public:
  Recorder(dds::Node& node, const std::string& topic) : node_(node) {
    fdds::Topic* t = node.topic(topic, fdds::TypeSupport(new PubSub()));
    reader_ = node.subscriber()->create_datareader(t, dds::Node::reader_qos(dds::Durability::kStream), this);
    if (!reader_) throw std::runtime_error("cannot read " + topic);
  }
  ~Recorder() {
    reader_->set_listener(nullptr);
    node_.subscriber()->delete_datareader(reader_);
  }
  std::vector<Stamped> samples() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_;
  }
  size_t count() const { return received_.load(); }
  // Waits until `n` samples came, at most until `deadline`.
  bool wait_for(size_t n, Clock::time_point deadline) {
    std::unique_lock<std::mutex> lock(mutex_);
    return came_.wait_until(lock, deadline, [&] { return samples_.size() >= n; });
  }

 private:
  void on_data_available(fdds::DataReader* reader) override {
    typename PubSub::type s;
    fdds::SampleInfo info;
    std::lock_guard<std::mutex> lock(mutex_);
    while (reader->take_next_sample(&s, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      samples_.push_back({key_of(s), s.stamp_ns(), info.source_timestamp.to_ns(), info.reception_timestamp.to_ns()});
      ++received_;
    }
    came_.notify_all();
  }

  dds::Node& node_;
  fdds::DataReader* reader_ = nullptr;
  mutable std::mutex mutex_;
  std::condition_variable came_;
  std::vector<Stamped> samples_;
  std::atomic<size_t> received_{0};
};

// A service's CPU time so far (s), from /proc/PID/stat; -1 once it is gone.
double cpu_s(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t close = text.rfind(')');  // the command may hold spaces
  if (close == std::string::npos) return -1.0;
  std::istringstream fields(text.substr(close + 2));
  std::string f;
  long ticks = 0;
  for (int i = 3; i <= 15 && fields >> f; ++i)
    if (i == 14 || i == 15) ticks += std::stol(f);  // utime, stime
  return static_cast<double>(ticks) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

struct Quantiles {
  double p50 = 0, p99 = 0, max = 0;
  size_t n = 0;
};
Quantiles quantiles(std::vector<double> us) {
  Quantiles q;
  q.n = us.size();
  if (us.empty()) return q;
  std::sort(us.begin(), us.end());
  auto at = [&](double p) { return us[static_cast<size_t>(p * static_cast<double>(us.size() - 1))]; };
  q.p50 = at(0.5), q.p99 = at(0.99), q.max = us.back();
  return q;
}

// Per unit (or joint), by frame time: when its sample went out.
using SentBy = std::unordered_map<std::string, std::unordered_map<int64_t, int64_t>>;
SentBy sent_by(const std::vector<Stamped>& samples) {
  SentBy m;
  for (const auto& s : samples) m[s.key][s.stamp_ns] = s.sent_ns;
  return m;
}
// The latest of `keys`' samples at `stamp` going out; -1 when one is missing.
int64_t latest(const SentBy& m, const std::vector<std::string>& keys, int64_t stamp) {
  int64_t t = -1;
  for (const auto& k : keys) {
    const auto a = m.find(k);
    if (a == m.end()) return -1;
    const auto b = a->second.find(stamp);
    if (b == a->second.end()) return -1;
    t = std::max(t, b->second);
  }
  return t;
}

void report(benchmark::State& state, const std::string& name, const Quantiles& q) {
  state.counters[name + "_p50_us"] = q.p50;
  state.counters[name + "_p99_us"] = q.p99;
  state.counters[name + "_max_us"] = q.max;
}

// The session of `scenario` on `rig` simulated and calibrated once per rig.
const magdot::test::CalibratedSession& session(const std::string& name, const std::string& rig,
                                                const std::string& scenario) {
  static std::map<std::string, magdot::test::CalibratedSession> made;
  auto it = made.find(name);
  if (it == made.end()) it = made.emplace(name, magdot::test::simulate_and_calibrate(name, rig, scenario)).first;
  return it->second;
}

// Frame time at the start of a session left out of the latencies.
constexpr double kStart_s = 2.0;

// Runs the services on `s` played at `speed`, and reports. `cpu`: the one
// CPU every service runs on (taskset -c), else wherever the kernel puts them.
void run_live(benchmark::State& state, const magdot::test::CalibratedSession& s, double rate_hz, double speed,
              double duration_s, const std::string& cpu = "") {
  const magdot::Rig rig = magdot::load_rig(s.rig);
  const std::string domain = std::to_string(150 + ::getpid() % 40);
  ::setenv("MAGDOT_DOMAIN", domain.c_str(), 1);
  ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", magdot::test::source_path("tests/support/fastdds_loopback.xml").c_str(),
           1);
  std::vector<std::string> units, joints;
  for (const auto& u : rig.units) units.push_back(u.id);
  for (const auto& j : rig.joints) joints.push_back(j.id);
  const size_t frames = static_cast<size_t>(std::llround(duration_s * rate_hz));
  for (auto _ : state) {
    dds::Node node("magdot-live-bench", std::stoi(domain));
    Recorder<msg::UnitFramePubSubType> raw(node, dds::kRawTopic), calibrated(node, dds::kCalibratedTopic);
    Recorder<msg::JointAnglesPubSubType> angles(node, dds::kJointAnglesTopic);
    Recorder<msg::SkeletonPubSubType> skeletons(node, dds::kSkeletonTopic);
    const std::string bin = magdot::test::build_dir() + "/bin/";
    auto start = [&](const std::string& program, std::vector<std::string> args, const char* readers) {
      args.insert(args.end(), {"--wait-subscribers", readers, "--wait-timeout", "60"});
      if (cpu.empty()) return std::make_unique<Process>(bin + program, args);
      args.insert(args.begin(), {"-c", cpu, bin + program});  // taskset execs the service: the same pid
      return std::make_unique<Process>("/usr/bin/taskset", args);
    };
    auto body_model = start("magdot-body-model", {"--rig", s.rig}, "1");
    auto tracking = start("magdot-tracking", {"--rig", s.rig, "--reorder-window", "0"}, "2");
    auto calibration = start("magdot-calibration", {"--rig", s.rig, "--cal", s.cal}, "2");
    std::ostringstream sp;
    sp << speed;
    auto acquisition = start("magdot-acquisition", {"--rig", s.rig, "--input", s.session, "--speed", sp.str()}, "2");
    // The steady part: from a fifth of the frames in to four fifths.
    const auto deadline = Clock::now() + std::chrono::seconds(static_cast<long>(60 + 3 * duration_s / speed));
    const std::vector<int> pids = {acquisition->pid(), calibration->pid(), tracking->pid(), body_model->pid()};
    std::vector<double> cpu0(pids.size()), cpu1(pids.size());
    raw.wait_for(units.size() * frames / 5, deadline);
    const auto w0 = Clock::now();
    for (size_t i = 0; i < pids.size(); ++i) cpu0[i] = cpu_s(pids[i]);
    raw.wait_for(units.size() * frames * 4 / 5, deadline);
    const auto w1 = Clock::now();
    for (size_t i = 0; i < pids.size(); ++i) cpu1[i] = cpu_s(pids[i]);
    const auto acq = acquisition->finish(false, static_cast<int>(60 + 2 * duration_s / speed));
    // Everything sent has come, or two seconds passed without a sample.
    for (size_t seen = SIZE_MAX; seen != angles.count() + skeletons.count();) {
      seen = angles.count() + skeletons.count();
      angles.wait_for(joints.size() * frames, std::min(deadline, Clock::now() + std::chrono::seconds(2)));
      skeletons.wait_for(frames, std::min(deadline, Clock::now() + std::chrono::seconds(2)));
    }
    const auto bm = body_model->finish(true, 10), trk = tracking->finish(true, 10), cal = calibration->finish(true, 10);
    if (acq.exit_code != 0 || cal.exit_code != 0 || trk.exit_code != 0 || bm.exit_code != 0) {
      state.SkipWithError(("a service failed:\n" + acq.err + cal.err + trk.err + bm.err).c_str());
      return;
    }
    const double wall = std::chrono::duration<double>(w1 - w0).count();
    const char* const service[] = {"acquisition", "calibration", "tracking", "body_model"};
    double total = 0;
    for (size_t i = 0; i < pids.size(); ++i) {
      const double share = cpu0[i] < 0 || cpu1[i] < 0 ? -1 : 100.0 * (cpu1[i] - cpu0[i]) / wall;
      state.counters[std::string("cpu_") + service[i] + "_pct"] = share;
      total += share;
    }
    state.counters["cpu_all_services_pct"] = total;

    const auto raw_s = raw.samples(), cal_s = calibrated.samples(), ang_s = angles.samples(),
               skel_s = skeletons.samples();
    const SentBy raw_out = sent_by(raw_s), cal_out = sent_by(cal_s), ang_out = sent_by(ang_s);
    std::map<std::string, std::vector<std::string>> pair;
    for (const auto& j : rig.joints) pair[j.id] = {j.proximal, j.distal};
    // The steady state: frames from kStart_s of frame time on. Before, each
    // joint's first frames go through the global start (a multi-start
    // solve, tens of ms) and through endpoints just matched.
    int64_t first = INT64_MAX;
    for (const auto& r : raw_s) first = std::min(first, r.stamp_ns);
    const auto steady = [&](const Stamped& x) { return x.stamp_ns >= first + static_cast<int64_t>(kStart_s * 1e9); };
    std::vector<double> to_angle, to_skeleton, hop_cal, hop_trk, hop_bm, hop_out, at_start;
    for (const auto& c : cal_s)
      if (const int64_t r = latest(raw_out, {c.key}, c.stamp_ns); r >= 0 && steady(c))
        hop_cal.push_back((c.sent_ns - r) * 1e-3);
    for (const auto& a : ang_s) {
      const int64_t r = latest(raw_out, pair[a.key], a.stamp_ns), c = latest(cal_out, pair[a.key], a.stamp_ns);
      if (r >= 0) (steady(a) ? to_angle : at_start).push_back((a.came_ns - r) * 1e-3);
      if (c >= 0 && steady(a)) hop_trk.push_back((a.sent_ns - c) * 1e-3);
    }
    for (const auto& k : skel_s) {
      if (!steady(k)) continue;
      if (const int64_t r = latest(raw_out, units, k.stamp_ns); r >= 0) to_skeleton.push_back((k.came_ns - r) * 1e-3);
      if (const int64_t a = latest(ang_out, joints, k.stamp_ns); a >= 0) hop_bm.push_back((k.sent_ns - a) * 1e-3);
      hop_out.push_back((k.came_ns - k.sent_ns) * 1e-3);
    }
    state.counters["start_frame_to_angle_max_us"] = quantiles(at_start).max;
    report(state, "frame_to_angle", quantiles(to_angle));
    report(state, "frame_to_skeleton", quantiles(to_skeleton));
    report(state, "hop_calibration", quantiles(hop_cal));
    report(state, "hop_tracking", quantiles(hop_trk));
    report(state, "hop_body_model", quantiles(hop_bm));
    report(state, "hop_delivery", quantiles(hop_out));
    const double expected = static_cast<double>(frames);
    state.counters["unit_frames_per_s"] = rate_hz * speed * static_cast<double>(units.size());
    state.counters["frames_sent_pct"] = 100.0 * static_cast<double>(raw_s.size()) / (expected * units.size());
    state.counters["angles_pct"] = 100.0 * static_cast<double>(ang_s.size()) / (expected * joints.size());
    state.counters["skeletons_pct"] = 100.0 * static_cast<double>(skel_s.size()) / expected;
  }
}

}  // namespace

namespace {

const magdot::test::CalibratedSession& body_session() {
  return session("live_body", "config/rigs/body.yaml",
                          "seed: 71\nrate_hz: 200\nduration_s: 20\nmotions:\n"
                          "  knee_l: [{gait: {style: walk, duration_s: 20}}]\n"
                          "  knee_r: [{gait: {style: walk, duration_s: 20, stride_hz: 0.92}}]\n"
                          "  hip_l: [{sweep: {from_deg: 75, to_deg: 105, period_s: 1.11, cycles: 18}}]\n"
                          "  hip_r: [{sweep: {from_deg: 105, to_deg: 75, period_s: 1.11, cycles: 18}}]\n"
                          "  shoulder_l: [{sweep: {from_deg: 20, to_deg: 40, from_phi_deg: 80, to_phi_deg: 100, "
                          "period_s: 1.11, cycles: 18}}]\n"
                          "  shoulder_r: [{sweep: {from_deg: 40, to_deg: 20, from_phi_deg: 100, to_phi_deg: 80, "
                          "period_s: 1.11, cycles: 18}}]\n"
                          "  elbow_l: [{sweep: {from_deg: 10, to_deg: 45, period_s: 1.11, cycles: 18}}]\n"
                          "  elbow_r: [{sweep: {from_deg: 45, to_deg: 10, period_s: 1.11, cycles: 18}}]\n"
                          "  wrist_l: [{random: {duration_s: 20, theta_min_deg: 15, theta_max_deg: 40}}]\n"
                          "  wrist_r: [{random: {duration_s: 20, theta_min_deg: 15, theta_max_deg: 40}}]\n"
                          "calibration: {bias_s: 5, thermal_s: 60, iron_s: 30}\n");
}

void BM_LiveBody(benchmark::State& state) { run_live(state, body_session(), 200, 1, 20); }
BENCHMARK(BM_LiveBody)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

// The same with the four services on one CPU, the last (this program's
// readers wherever the kernel puts them): a sample's reader woken on the
// writer's CPU costs this virtual machine no interrupt between CPUs.
void BM_LiveBodyOneCpu(benchmark::State& state) {
  run_live(state, body_session(), 200, 1, 20, std::to_string(std::thread::hardware_concurrency() - 1));
}
BENCHMARK(BM_LiveBodyOneCpu)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

// The same over UDP alone (MAGDOT_TRANSPORT=udp, as a deployment that
// restarts its services runs), for every participant of the run.
void BM_LiveBodyUdp(benchmark::State& state) {
  const magdot::test::EnvForScope udp("MAGDOT_TRANSPORT", "udp");
  run_live(state, body_session(), 200, 1, 20);
}
BENCHMARK(BM_LiveBodyUdp)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

void BM_LiveElbow(benchmark::State& state) {
  const auto& s = session("live_elbow", "config/rigs/elbow.yaml",
                          "seed: 72\nrate_hz: 200\nduration_s: 80\n"
                          "motions: {elbow: [{sweep: {from_deg: 0, to_deg: 120, period_s: 4, cycles: 20}}]}\n"
                          "calibration: {bias_s: 5, thermal_s: 60, iron_s: 30}\n");
  run_live(state, s, 200, static_cast<double>(state.range(0)), 80);
}
BENCHMARK(BM_LiveElbow)->Arg(5)->Arg(10)->Arg(20)->Arg(40)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
