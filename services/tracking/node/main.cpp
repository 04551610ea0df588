// magdot-tracking: takes calibrated unit frames from magdot/calibrated and
// the calibration in force from magdot/calibration, tracks every joint of
// the rig with the same TrackingStage as `magdot replay`, and publishes
// magdot/joint_angles and, per unit, magdot/magnet_pose. The logic is
// TrackingService.
#include "common/rig.h"
#include "dds/convert.h"
#include "cli/tracker_options.h"
#include "dds/service.h"
#include "tracking/node/tracking_service.h"

namespace magdot {

int service_main(int argc, char** argv) {
  CLI::App app{"MagDot tracking service: magdot/calibrated -> magdot/joint_angles, magdot/magnet_pose",
               "magdot-tracking"};
  dds::ServiceOptions so;
  std::string rig_path;
  tracking::TrackingServiceOptions o;
  app.add_option("--rig", rig_path, "Rig YAML file")->required()->check(CLI::ExistingFile);
  app.add_option("--reorder-window", o.reorder_window_s,
                 "Seconds of frame time a unit's frame may arrive behind later frames of its joint's units and still be "
                 "paired in order; the latency paid for order (default 0.25; more when replaying faster than real "
                 "time; 0: a frame goes on once its partner's frame at its time came)")
      ->check(CLI::NonNegativeNumber);
  cli::add_tracker_options(&app, o.localizer, &o.method);
  cli::add_smoothing_options(&app, o.smoothing, false, false);
  dds::add_service_options(app, so);
  return dds::run_service(app, so, argc, argv, [&] {
    const Rig rig = load_rig(rig_path);
    dds::check_rig_fits(rig);
    tracking::TrackingService service(rig, o, dds::domain_from_env(so.domain));
    dds::wait_for_subscribers(service.output(), so, dds::kJointAnglesTopic);
    dds::run_until_stopped(service, "magdot-tracking");
  });
}

}  // namespace magdot

int main(int argc, char** argv) { return magdot::service_main(argc, argv); }
