// magdot-calibration: takes raw unit frames from magdot/raw, applies the
// calibration file's thermal, bias and iron corrections, publishes them on
// magdot/calibrated, and the calibration in force on magdot/calibration
// (transient-local). The logic is CalibrationService.
#include "calibration/node/calibration_service.h"
#include "common/rig.h"
#include "dds/convert.h"
#include "dds/service.h"

namespace magdot {

int service_main(int argc, char** argv) {
  CLI::App app{"MagDot calibration service: magdot/raw -> magdot/calibrated", "magdot-calibration"};
  dds::ServiceOptions so;
  std::string rig_path, cal_path;
  app.add_option("--rig", rig_path, "Rig YAML file")->required()->check(CLI::ExistingFile);
  app.add_option("--cal", cal_path,
                 "Calibration file (magdot calibrate); without one the frames pass uncorrected, with their noise "
                 "sigma and clipped axes")
      ->check(CLI::ExistingFile);
  dds::add_service_options(app, so);
  return dds::run_service(app, so, argc, argv, [&] {
    const Rig rig = load_rig(rig_path);
    dds::check_rig_fits(rig);
    calibration::CalibrationService service(rig, cal_path, dds::domain_from_env(so.domain));
    dds::wait_for_subscribers(service.output(), so, dds::kCalibratedTopic);
    dds::run_until_stopped(service, "magdot-calibration");
  });
}

}  // namespace magdot

int main(int argc, char** argv) { return magdot::service_main(argc, argv); }
