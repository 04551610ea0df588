// magdot-tracking: takes calibrated unit frames from magdot/calibrated and
// the calibration in force from magdot/calibration, tracks every joint of
// the rig with the same TrackingStage as `magdot replay`, and publishes
// magdot/joint_angles and, where a unit localised its partner's magnet,
// magdot/magnet_pose.
#include <chrono>
#include <cstdio>
#include <deque>

#include "calibration/calibration_file.h"
#include "common/error.h"
#include "common/rig.h"
#include "dds/convert.h"
#include "dds/node.h"
#include "dds/service.h"
#include "dds/status.h"
#include "pipeline/pipeline.h"
#include "pipeline/time_order.h"
#include "pipeline/tracker_options.h"

namespace magdot {

int service_main(int argc, char** argv) {
  CLI::App app{"MagDot tracking service: magdot/calibrated -> magdot/joint_angles, magdot/magnet_pose",
               "magdot-tracking"};
  dds::ServiceOptions so;
  pipeline::TrackerOptions to;
  std::string rig_path;
  double reorder_window_s = 0.25;
  app.add_option("--rig", rig_path, "Rig YAML file")->required()->check(CLI::ExistingFile);
  app.add_option("--reorder-window", reorder_window_s,
                 "Seconds of frame time a unit's frame may arrive behind later frames and still be paired in order; "
                 "the latency paid for order (default 0.25; more when replaying faster than real time)")
      ->check(CLI::NonNegativeNumber);
  pipeline::add_tracker_options(&app, to, true);
  dds::add_service_options(app, so);
  return dds::run_service(app, argc, argv, [&] {
    const Rig rig = load_rig(rig_path);
    dds::check_rig_fits(rig);
    dds::Node node("magdot-tracking", dds::domain_from_env(so.domain));
    dds::StatusReporter status(node, "tracking");
    dds::Writer<msg::JointAnglesPubSubType> angles_out(node, dds::kJointAnglesTopic);
    dds::Writer<msg::MagnetPosePubSubType> poses_out(node, dds::kMagnetPoseTopic);
    dds::wait_for_subscribers(angles_out, so, dds::kJointAnglesTopic);
    dds::Reader<msg::CalibrationDocPubSubType> cal_in(node, dds::kCalibrationTopic, dds::Durability::kLatched);
    dds::Reader<msg::UnitFramePubSubType> in(node, dds::kCalibratedTopic);

    // Frames wait for the calibration in force: its skin correction and
    // background references change the estimates.
    std::fprintf(stderr, "magdot-tracking: waiting for %s\n", dds::kCalibrationTopic);
    // The first document of this rig is the one used; another rig's, or one
    // that does not fit this rig, is refused and counted.
    dds::Counters c;
    const std::string rig_name = dds::rig_name(rig);
    std::optional<msg::CalibrationDoc> doc;
    std::optional<calibration::Calibration> cal;
    while (!doc && !dds::stop_requested()) {
      auto d = cal_in.pop(std::chrono::milliseconds(100));
      if (!d) continue;
      try {
        if (d->rig() != rig_name) fail(dds::kCalibrationTopic, 0, "rig", "for rig '" + d->rig().to_string() + "', not '" + rig_name + "'");
        if (!d->yaml().empty()) {
          cal = calibration::parse_calibration(d->yaml(), std::string(dds::kCalibrationTopic) + " (" + d->source() + ")");
          cal->check_against(rig);
        }
        doc = d;
      } catch (const Error& e) {
        cal.reset();
        c.refuse("magdot-tracking", e.what());
      }
    }
    if (!doc) return;
    std::fprintf(stderr, "magdot-tracking: calibration %s\n", doc->yaml().empty() ? "none (uncorrected frames)" : doc->source().c_str());

    dds::SequenceGaps gaps;
    pipeline::TrackingStage stage(rig, cal ? &*cal : nullptr, to.tracking_method(), to.localizer(),
                                  [&](const Joint& j, double t, const tracking::JointEstimate& e) {
                                    msg::JointAngles m = dds::joint_angles_msg(j, t, e);
                                    if (angles_out.write(m)) ++c.published;
                                    for (auto& p : dds::magnet_pose_msgs(rig, j, t, e)) poses_out.write(p);
                                  });
    // Frames go to the stage in time order across units, as replay reads them.
    std::vector<std::string> units;
    for (const auto& j : rig.joints) units.push_back(j.proximal), units.push_back(j.distal);
    constexpr size_t kMaxHeld = 4096;
    pipeline::TimeOrderBuffer order(units, reorder_window_s, kMaxHeld, [&](const UnitFrame& f) { stage.feed(f); });
    auto last_frame = std::chrono::steady_clock::now();
    bool idle = true;
    unsigned long long unprocessed = 0;  // left in the queue at a stop
    auto sync = [&] {
      const auto& k = stage.counts();
      c.dropped = static_cast<unsigned long long>(k.unpaired + k.unsolved) + gaps.missing() + unprocessed;
    };
    while (!dds::stop_requested()) {
      const auto m = in.pop(std::chrono::milliseconds(100));
      sync();
      status.tick(c);
      if (!m) {
        // Half a second without frames: the stream paused or a unit went
        // quiet. Solve what waits, so its estimates go out now.
        if (!idle && std::chrono::steady_clock::now() - last_frame > std::chrono::milliseconds(500)) {
          order.flush();
          stage.finish();
          idle = true;
        }
        continue;
      }
      last_frame = std::chrono::steady_clock::now();
      idle = false;
      ++c.received;
      gaps.feed(m->unit().to_string(), m->seq());
      try {
        order.push(dds::from_msg(*m, rig, dds::kCalibratedTopic));
      } catch (const Error& e) {
        c.refuse("magdot-tracking", e.what());
      }
    }
    unprocessed = in.pending();
    order.flush();
    stage.finish();
    sync();
    angles_out.flush(std::chrono::seconds(5));
    poses_out.flush(std::chrono::seconds(5));
    std::fprintf(stderr, "magdot-tracking: %s, %llu missing upstream, %ld out of time order\n",
                 pipeline::format_counts(stage.counts()).c_str(), gaps.missing(), order.late());
    if (in.lost() > 0) std::fprintf(stderr, "magdot-tracking: the middleware reported %ld samples lost\n", in.lost());
    status.final(c);
  });
}

}  // namespace magdot

int main(int argc, char** argv) { return magdot::service_main(argc, argv); }
