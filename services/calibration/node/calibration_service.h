#pragma once
// The calibration service's logic over DDS: magdot/raw in, the calibration
// file's corrections (the FrameCorrector `magdot replay` uses), magdot/
// calibrated out, the calibration in force latched on magdot/calibration,
// and the stream's position latched on magdot/stream_position. main.cpp parses the options and runs it.
#include <optional>
#include <string>

#include "common/calibration_file.h"
#include "calibration/frame_corrector.h"
#include "common/rig.h"
#include "dds/service_loop.h"
#include "dds/status.h"

namespace magdot::calibration {

class CalibrationService : public dds::ServiceNode {
 public:
  // `cal_path` empty: frames pass uncorrected, with their σ and clipped axes.
  // Throws Error when the calibration does not fit the rig.
  CalibrationService(const Rig& rig, const std::string& cal_path, int domain);
  dds::Writer<msg::UnitFramePubSubType>& output() { return out_; }
  void step(std::chrono::milliseconds timeout) override;
  void stop(std::chrono::milliseconds deadline) override;
  const dds::Counters& counters() const override { return c_; }

 private:
  void handle(const msg::UnitFrame& m);
  void sync();

  const Rig& rig_;
  std::optional<Calibration> cal_;
  FrameCorrector corrector_;
  dds::Node node_;
  dds::StatusReporter status_;
  dds::Writer<msg::CalibrationDocPubSubType> doc_out_;
  dds::Writer<msg::UnitFramePubSubType> out_;
  // The last frame of each unit that arrived: where a restarted source
  // continues (magdot/stream_position).
  dds::Writer<msg::StreamPositionPubSubType> position_out_;
  dds::Reader<msg::UnitFramePubSubType> in_;
  dds::Counters c_;
  dds::SequenceGaps gaps_;
};

}  // namespace magdot::calibration
