// magdot-acquisition: publishes raw unit frames on magdot/raw, from a
// recording (SPEC §4) or from the simulator running a scenario, paced at the
// recording's own rate times --speed (0: as fast as the readers take them),
// or from units on serial lines (--serial, firmware/PROTOCOL.md) as they
// come. The logic is AcquisitionService and SerialSource.
#include "acquisition/node/acquisition_service.h"
#include "acquisition/serial/serial_source.h"
#include "acquisition/sim/scenario.h"
#include "acquisition/sim/simulator.h"
#include "common/error.h"
#include "common/recording.h"
#include "common/rig.h"
#include "dds/convert.h"
#include "dds/mcap_frames.h"
#include "dds/service.h"

namespace magdot {

namespace {

void run_serial(const Rig& rig, const std::vector<std::string>& devices, long baud, const dds::ServiceOptions& so,
                bool resume) {
  acquisition::AcquisitionService service(rig, acquisition::AcquisitionService::kLive, dds::domain_from_env(so.domain),
                                          resume);
  dds::note_security("magdot-acquisition");
  dds::wait_for_subscribers(service.output(), so, dds::kRawTopic);
  // Opened once someone listens: what a unit sends before is not held in a
  // backlog that would arrive in one burst (and say nothing of its clock).
  acquisition::serial::SerialSource source(rig, devices, baud);
  auto count = [&] {
    const acquisition::serial::LinkCounts l = source.link();
    service.count_source("link", source.missing(),
                         {{"crc_errors", l.crc_errors}, {"malformed", l.malformed}, {"resyncs", l.resyncs},
                          {"bytes_skipped", l.bytes_skipped}});
  };
  bool signalled = false;
  try {
    source.run([&](const UnitFrame& f) { service.frame(f); },
               [&](const std::string& reason, const std::string& message) { service.refuse(reason, message); },
               [] { return dds::stop_requested(); }, count);
  } catch (const acquisition::Stopped&) {
    signalled = true;
  }
  count();
  for (const auto& u : rig.units)
    if (u.id != source.clocks().reference() && source.clocks().drift_ppm(u.id) != 0.0)
      std::fprintf(stderr, "magdot-acquisition: unit %s's clock runs %+.1f ppm against %s's\n", u.id.c_str(),
                   source.clocks().drift_ppm(u.id), source.clocks().reference().c_str());
  service.stop(signalled || dds::stop_requested() ? dds::kStopFlushDeadline : dds::kEndOfInputFlushDeadline);
}

}  // namespace

int service_main(int argc, char** argv) {
  CLI::App app{"MagDot acquisition service: publishes raw unit frames on magdot/raw", "magdot-acquisition"};
  dds::ServiceOptions so;
  std::string rig_path, input, scenario;
  std::vector<std::string> serial;
  long baud = acquisition::serial::kUnitBaud;
  double speed = 1.0;
  bool resume = false;
  app.add_option("--rig", rig_path, "Rig YAML file")->required()->check(CLI::ExistingFile);
  auto* in = app.add_option("--input", input, "Raw recording to publish (session.csv, SPEC §4, or an MCAP file of magdot echo --format mcap)");
  app.add_option("--scenario", scenario, "Scenario to simulate live instead (config/scenarios/)")->excludes(in);
  auto* ser = app.add_option("--serial", serial,
                              "A unit's serial line (a tty, or the pty magdot-device-sim prints); repeat it, one per "
                              "unit. Frames go out as they come")
                  ->excludes(in);
  app.add_option("--baud", baud, "Baud rate of the serial lines (default 1000000, the unit's)")->needs(ser);
  app.get_option("--scenario")->excludes(ser);
  auto* sp = app.add_option("--speed", speed, "Pace: 1 real time, 2 twice as fast, 0 as fast as the readers take (default 1)")
      ->check(CLI::NonNegativeNumber);
  sp->excludes(ser);
  app.add_flag("--resume", resume,
               "Continue the stream of a run that stopped (a crash, a restart): the same session, only the frames "
               "after the last one of each unit that reached calibration (magdot/stream_position); without one, a "
               "new session");
  dds::add_service_options(app, so);
  return dds::run_service(app, so, argc, argv, [&] {
    if (input.empty() && scenario.empty() && serial.empty())
      fail("", 0, "--input", "give a recording (--input), a scenario (--scenario) or serial lines (--serial)");
    const Rig rig = load_rig(rig_path);
    dds::check_rig_fits(rig);
    if (!serial.empty()) return run_serial(rig, serial, baud, so, resume);
    std::optional<sim::Scenario> sc;
    if (!scenario.empty()) sc = sim::load_scenario(scenario, rig);
    std::unique_ptr<FrameSource> reader;
    if (!input.empty()) reader = dds::open_frame_source(input, rig);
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
