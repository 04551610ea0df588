// magdot-acquisition: publishes raw unit frames on magdot/raw, from a
// recording (SPEC §4) or from the simulator running a scenario, paced at the
// recording's own rate times --speed (0: as fast as the readers take them).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

#include "acquisition/sim/scenario.h"
#include "acquisition/sim/simulator.h"
#include "common/error.h"
#include "common/recording.h"
#include "common/rig.h"
#include "dds/convert.h"
#include "dds/node.h"
#include "dds/service.h"
#include "dds/status.h"

namespace magdot {
namespace {

// Thrown from the simulator's sink to end a live simulation on a signal.
struct Stopped {};

class Publishing : public sim::SimulationSink {
 public:
  Publishing(dds::Node& node, double speed)
      : writer_(node, dds::kRawTopic), status_(node, "acquisition"), speed_(speed) {}

  void frame(const UnitFrame& f) override {
    if (dds::stop_requested()) throw Stopped{};
    ++c_.received;
    if (speed_ > 0) {
      if (!t0_) t0_ = f.t_s, start_ = std::chrono::steady_clock::now();
      const auto due = start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>((f.t_s - *t0_) / speed_));
      // In slices, so that a gap in the recording does not hold off a signal.
      while (std::chrono::steady_clock::now() < due) {
        if (dds::stop_requested()) throw Stopped{};
        std::this_thread::sleep_until(std::min(due, std::chrono::steady_clock::now() + std::chrono::milliseconds(50)));
      }
    }
    msg::UnitFrame m = dds::raw_frame_msg(f, seq_[f.unit]++, model_);
    if (writer_.write(m)) ++c_.published;
    status_.tick(c_);
  }
  dds::Writer<msg::UnitFramePubSubType>& writer() { return writer_; }
  void finish() {
    writer_.flush(std::chrono::seconds(10));
    status_.final(c_);
  }

 private:
  dds::Writer<msg::UnitFramePubSubType> writer_;
  dds::StatusReporter status_;
  dds::Counters c_;
  double speed_;
  std::optional<double> t0_;
  std::chrono::steady_clock::time_point start_;
  std::map<std::string, uint64_t> seq_;
  SensorModel model_;
};

}  // namespace

int service_main(int argc, char** argv) {
  CLI::App app{"MagDot acquisition service: publishes raw unit frames on magdot/raw", "magdot-acquisition"};
  dds::ServiceOptions so;
  std::string rig_path, input, scenario;
  double speed = 1.0;
  app.add_option("--rig", rig_path, "Rig YAML file")->required()->check(CLI::ExistingFile);
  auto* in = app.add_option("--input", input, "Raw recording to publish (session.csv, SPEC §4)");
  app.add_option("--scenario", scenario, "Scenario to simulate live instead (config/scenarios/)")->excludes(in);
  app.add_option("--speed", speed, "Pace: 1 real time, 2 twice as fast, 0 as fast as the readers take (default 1)")
      ->check(CLI::NonNegativeNumber);
  dds::add_service_options(app, so);
  return dds::run_service(app, argc, argv, [&] {
    if (input.empty() && scenario.empty()) fail("", 0, "--input", "give a recording (--input) or a scenario (--scenario)");
    const Rig rig = load_rig(rig_path);
    dds::check_rig_fits(rig);
    std::optional<sim::Scenario> sc;
    if (!scenario.empty()) sc = sim::load_scenario(scenario, rig);
    std::optional<RawRecordingReader> reader;
    if (!input.empty()) reader.emplace(input, &rig);
    dds::Node node("magdot-acquisition", dds::domain_from_env(so.domain));
    Publishing out(node, speed);
    dds::wait_for_subscribers(out.writer(), so, dds::kRawTopic);
    try {
      if (reader) {
        UnitFrame f;
        while (reader->next(f)) out.frame(f);
      } else {
        sim::Simulator simulator(rig, *sc);
        simulator.run_session(out);
      }
    } catch (const Stopped&) {
      // a signal: report what went out
    }
    out.finish();
  });
}

}  // namespace magdot

int main(int argc, char** argv) { return magdot::service_main(argc, argv); }
