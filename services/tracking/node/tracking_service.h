#pragma once
// The tracking service's logic over DDS: the calibration in force from
// magdot/calibration, calibrated frames from magdot/calibrated put back in
// time order, every joint tracked by the TrackingStage `magdot replay` runs,
// magdot/joint_angles and magdot/magnet_pose out. main.cpp parses the
// options and runs it.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>

#include "common/calibration_file.h"
#include "common/rig.h"
#include "dds/service_loop.h"
#include "dds/status.h"
#include "pipeline/pipeline.h"
#include "pipeline/time_order.h"
#include "tracking/joint_tracker.h"
#include "tracking/localizer.h"
#include "tracking/motion_filter.h"

namespace magdot::tracking {

struct TrackingServiceOptions {
  Method method = Method::kJoint;
  LocalizerOptions localizer;
  // Seconds of frame time a unit's frame may arrive behind later frames of
  // its joint's units and still be paired in order: the latency paid for
  // order (0: a frame goes on once its partner's frame at its time came).
  double reorder_window_s = 0.25;
  // The motion filter of each joint's angles (none by default).
  SmoothingOptions smoothing;
};

class TrackingService : public dds::ServiceNode {
 public:
  TrackingService(const Rig& rig, const TrackingServiceOptions& o, int domain);
  dds::Writer<msg::JointAnglesPubSubType>& output() { return angles_out_; }
  // Whether the calibration in force has come (frames wait until it has).
  bool calibrated() const { return stage_ != nullptr; }
  void step(std::chrono::milliseconds timeout) override;
  void stop(std::chrono::milliseconds deadline) override;
  const dds::Counters& counters() const override { return c_; }

 private:
  void take_calibration(const msg::CalibrationDoc& d);
  void handle(const msg::UnitFrame& m);
  void publish(const Joint& j, double t, const JointEstimate& e);
  void drain();  // solves what waits: the stream paused, or the service stops
  void sync();

  const Rig& rig_;
  TrackingServiceOptions o_;
  dds::Node node_;
  dds::StatusReporter status_;
  dds::Writer<msg::JointAnglesPubSubType> angles_out_;
  dds::Writer<msg::MagnetPosePubSubType> poses_out_;
  dds::Reader<msg::CalibrationDocPubSubType> cal_in_;
  dds::Reader<msg::UnitFramePubSubType> in_;
  std::optional<calibration::Calibration> cal_;
  std::unique_ptr<pipeline::TrackingStage> stage_;
  // Per joint, its two units' frames in time order: a joint waits for its
  // own units only.
  std::vector<std::unique_ptr<pipeline::TimeOrderBuffer>> order_;
  std::map<std::string, std::vector<size_t>> joints_of_;  // per unit, its joints' indices
  // Per unit, its session; per joint, the (time, seq) of its proximal
  // unit's frames on their way to the stage, so an estimate carries its
  // proximal frame's numbers.
  std::map<std::string, dds::Count> session_;
  std::map<std::string, std::map<double, dds::Count>> in_flight_;
  dds::Counters c_;
  dds::SequenceGaps gaps_;
  dds::Count unsent_poses_ = 0;
  std::chrono::steady_clock::time_point last_frame_;
  bool idle_ = true;
};

}  // namespace magdot::tracking
