#pragma once
// The acquisition service's logic over DDS: unit frames from a source (a
// recording, the simulator) numbered per unit within one session and
// published on magdot/raw, paced at the source's own rate times `speed`
// (0: as fast as the readers take them). main.cpp picks the source.
#include <chrono>
#include <map>
#include <optional>
#include <string>

#include "acquisition/sim/simulator.h"
#include "common/recording.h"
#include "common/rig.h"
#include "common/sensor_model.h"
#include "dds/service_loop.h"
#include "dds/status.h"

namespace magdot::acquisition {

// Thrown from frame() to end a source on a signal.
struct Stopped {};

class AcquisitionService : public sim::SimulationSink {
 public:
  // The pace of a source that paces itself (units on serial lines): each
  // frame goes out as it comes.
  static constexpr double kLive = -1.0;

  // `resume`: continue the stream of a run that stopped, after the last
  // frame of each unit that arrived downstream (magdot/stream_position,
  // which calibration holds): the same session, the next numbers, only the
  // later frames. Without positions to continue, a new session.
  AcquisitionService(const Rig& rig, double speed, int domain, bool resume = false);
  dds::Writer<msg::UnitFramePubSubType>& output() { return out_; }
  uint64_t session() const { return session_; }
  // Publishes one frame when it is due; throws Stopped on a signal.
  void frame(const UnitFrame& f) override;
  // A frame the source refused (bad input, by reason): received, counted.
  void refuse(const std::string& reason, const std::string& message);
  // What the source lost before this service received it (`key`: "link",
  // frames the units numbered that never came) and what its lines noticed
  // (CRC errors, resynchronisations: not frames, so outside the balance).
  void count_source(const std::string& key, dds::Count lost, const std::map<std::string, dds::Count>& link);
  // The source ended, or a signal: flushes within `deadline`, counts what
  // the readers had not acknowledged by then, reports.
  void stop(std::chrono::milliseconds deadline);
  const dds::Counters& counters() const { return c_; }

 private:
  void wait_until_due(double t_s);
  void take_positions(const Rig& rig);

  double speed_;
  uint64_t session_;
  dds::Node node_;
  dds::Writer<msg::UnitFramePubSubType> out_;
  std::map<std::string, int64_t> resume_after_;  // per unit: the last stamp that arrived before a restart
  dds::StatusReporter status_;
  dds::Counters c_;
  std::optional<double> t0_;
  std::chrono::steady_clock::time_point start_;
  std::map<std::string, uint64_t> seq_;
  SensorModel model_;
};

}  // namespace magdot::acquisition
