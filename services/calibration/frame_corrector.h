#pragma once
// The calibration stage's correction of each frame, offline and in the
// service alike (SPEC §1, paper Sec. 3.3.1 and 3.4).
#include "common/calibration_file.h"
#include "common/recording.h"
#include "common/rig.h"
#include "common/sensor_model.h"

namespace magdot::calibration {

// Eq. 15: the factor (1 + k (T − T_ref)) of one sensor's axis; 1 without a
// thermal calibration.
double thermal_factor(const UnitCalibration& u, int sensor, int axis, double temp_C);

// Records each reading's noise σ and clipped axes from the raw field (SPEC
// §1), then applies thermal correction, bias removal and the iron map, in
// place. What is left is the partner's magnet plus any change of the
// uniform background. Without a calibration only σ and the clipped axes are
// set. Throws Error when the frame's unit has no calibration.
class FrameCorrector {
 public:
  FrameCorrector(const Rig& rig, const Calibration* cal);
  void apply(UnitFrame& frame) const;

 private:
  const Calibration* cal_;
  SensorModel model_;
};

}  // namespace magdot::calibration
