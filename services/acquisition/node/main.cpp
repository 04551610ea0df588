// magdot-acquisition: publishes raw unit frames on magdot/raw, from a
// recording (SPEC §4) or from the simulator running a scenario, paced at the
// recording's own rate times --speed (0: as fast as the readers take them).
// The logic is AcquisitionService.
#include "acquisition/node/acquisition_service.h"
#include "acquisition/sim/scenario.h"
#include "acquisition/sim/simulator.h"
#include "common/error.h"
#include "common/recording.h"
#include "common/rig.h"
#include "dds/convert.h"
#include "dds/service.h"

namespace magdot {

int service_main(int argc, char** argv) {
  CLI::App app{"MagDot acquisition service: publishes raw unit frames on magdot/raw", "magdot-acquisition"};
  dds::ServiceOptions so;
  std::string rig_path, input, scenario;
  double speed = 1.0;
  bool resume = false;
  app.add_option("--rig", rig_path, "Rig YAML file")->required()->check(CLI::ExistingFile);
  auto* in = app.add_option("--input", input, "Raw recording to publish (session.csv, SPEC §4)");
  app.add_option("--scenario", scenario, "Scenario to simulate live instead (config/scenarios/)")->excludes(in);
  app.add_option("--speed", speed, "Pace: 1 real time, 2 twice as fast, 0 as fast as the readers take (default 1)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--resume", resume,
               "Continue the stream of a run that stopped (a crash, a restart): the same session, only the frames "
               "after the last one of each unit that reached calibration (magdot/stream_position); without one, a "
               "new session");
  dds::add_service_options(app, so);
  return dds::run_service(app, argc, argv, [&] {
    if (input.empty() && scenario.empty()) fail("", 0, "--input", "give a recording (--input) or a scenario (--scenario)");
    const Rig rig = load_rig(rig_path);
    dds::check_rig_fits(rig);
    std::optional<sim::Scenario> sc;
    if (!scenario.empty()) sc = sim::load_scenario(scenario, rig);
    std::optional<RawRecordingReader> reader;
    if (!input.empty()) reader.emplace(input, &rig);
    acquisition::AcquisitionService service(rig, speed, dds::domain_from_env(so.domain), resume);
    dds::note_security("magdot-acquisition");
    dds::wait_for_subscribers(service.output(), so, dds::kRawTopic);
    bool signalled = false;
    try {
      if (reader) {
        UnitFrame f;
        while (reader->next(f)) service.frame(f);
      } else {
        sim::Simulator simulator(rig, *sc);
        simulator.run_session(service);
      }
    } catch (const acquisition::Stopped&) {
      signalled = true;  // report what went out
    }
    // At the end of the input, downstream may still be taking the last
    // frames; after a signal, the stop is short.
    service.stop(signalled || dds::stop_requested() ? dds::kStopFlushDeadline : dds::kEndOfInputFlushDeadline);
  });
}

}  // namespace magdot

int main(int argc, char** argv) { return magdot::service_main(argc, argv); }
