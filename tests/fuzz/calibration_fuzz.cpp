// Fuzz target: the calibration file (calibration/calibration_file.h) and
// the same text as the magdot/calibration document the tracking service
// takes: parsed, checked against the elbow rig, written back and read again.
#include "common/calibration_file.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace magdot;
  fuzz::refused_or_parsed([&] {
    const calibration::Calibration cal = calibration::parse_calibration(fuzz::text(data, size), "fuzz.yaml");
    // What loads, writes back and loads the same.
    const std::string again = calibration::calibration_yaml(cal);
    calibration::parse_calibration(again, "again.yaml");
    cal.check_against(fuzz::elbow_rig());
  });
  return 0;
}
