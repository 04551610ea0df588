// The DDS helper between two participants of this process, with Fast DDS's
// intra-process shortcut turned off, so samples go over the transports the
// services use between processes (shared memory and UDP): a stream of
// ten-sensor unit frames, and one frame's latency from write to pop; each
// open (argument 0) and with DDS Security (1: authenticated, access
// controlled, encrypted, the governance of `magdot security init`).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <cstdlib>
#include <filesystem>

#include "dds/node.h"
#include "dds/security.h"
#include "magdot_idl/magdotPubSubTypes.h"

namespace {

namespace dds = magdot::dds;
namespace msg = magdot::msg;
using std::chrono::milliseconds;

int bench_domain() { return 200 + static_cast<int>(::getpid() % 30); }

void no_intraprocess() {
  eprosima::fastrtps::LibrarySettingsAttributes s;
  s.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(s);
}

// An identity allowed to publish and subscribe magdot/raw, made once.
std::string bench_identity() {
  static const std::string id = [] {
    const std::string dir =
        (std::filesystem::temp_directory_path() / ("magdot_bench_security_" + std::to_string(::getpid()))).string();
    std::filesystem::remove_all(dir);
    dds::init_security(dir);
    dds::add_identity(dir, "bench", {dds::kRawTopic}, {dds::kRawTopic});
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(
          std::filesystem::temp_directory_path() / ("magdot_bench_security_" + std::to_string(::getpid())), ec);
    });
    return dir + "/bench";
  }();
  return id;
}

// Sets MAGDOT_SECURITY for the participants made while it stands.
struct Secured {
  explicit Secured(bool on) {
    if (on) ::setenv("MAGDOT_SECURITY", bench_identity().c_str(), 1);
  }
  ~Secured() { ::unsetenv("MAGDOT_SECURITY"); }
};

// A writer and a reader on magdot/raw in two participants, matched.
struct Link {
  explicit Link(bool secured)
      : security(secured),
        a("bench-a", bench_domain()),
        b("bench-b", bench_domain()),
        w(a, dds::kRawTopic),
        r(b, dds::kRawTopic) {
    matched = w.wait_for_readers(1, milliseconds(10000));
  }
  Secured security;
  dds::Node a, b;
  dds::Writer<msg::UnitFramePubSubType> w;
  dds::Reader<msg::UnitFramePubSubType> r;
  bool matched = false;
};

msg::UnitFrame frame(uint64_t seq) {
  msg::UnitFrame f;
  f.unit(seq % 2 ? "elbow_d" : "elbow_p");
  f.seq(seq);
  f.readings().resize(10);
  for (unsigned short i = 0; i < 10; ++i) f.readings()[i].sensor(i);
  return f;
}

// Runs `body(writer, reader)` over a matched link, or skips the benchmark.
template <typename Body>
void with_link(benchmark::State& state, Body body) {
  no_intraprocess();
  Link link(state.range(0) == 1);
  if (!link.matched) {
    state.SkipWithError("no reader matched");
    return;
  }
  body(link.w, link.r);
}

// Throughput: 2000 frames written, all taken by the reader.
void BM_UnitFrameStream(benchmark::State& state) {
  with_link(state, [&](auto& w, auto& r) {
  constexpr int kFrames = 2000;
  uint64_t seq = 0;
  for (auto _ : state) {
    for (int i = 0; i < kFrames; ++i) {
      auto f = frame(seq++);
      w.write(f);
    }
    for (int i = 0; i < kFrames; ++i)
      if (!r.pop(milliseconds(10000))) state.SkipWithError("a frame did not come");
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * kFrames, benchmark::Counter::kIsRate);
  state.counters["lost"] = static_cast<double>(r.lost());
  });
}
BENCHMARK(BM_UnitFrameStream)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

// Latency: one frame at a time, write to pop; the median over iterations.
void BM_UnitFrameLatency(benchmark::State& state) {
  with_link(state, [&](auto& w, auto& r) {
  std::vector<double> us;
  uint64_t seq = 0;
  for (auto _ : state) {
    auto f = frame(seq++);
    const auto t0 = std::chrono::steady_clock::now();
    w.write(f);
    if (!r.pop(milliseconds(10000))) state.SkipWithError("a frame did not come");
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  std::nth_element(us.begin(), us.begin() + us.size() / 2, us.end());
  state.counters["median_us"] = us[us.size() / 2];
  });
}
BENCHMARK(BM_UnitFrameLatency)->Arg(0)->Arg(1)->UseRealTime()->Iterations(2000);

}  // namespace

BENCHMARK_MAIN();
