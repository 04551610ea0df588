#pragma once
// Thermal calibration (MagDot paper Sec. 3.4, Eq. 14–15) and the correction
// every later stage applies.
#include "calibration/calibration_file.h"
#include "common/recording.h"
#include "common/rig.h"
#include "common/sensor_model.h"

namespace magdot::calibration {

constexpr double kMinThermalSpan_C = 3.0;

// Per sensor and axis, fits k and the constant field c of
// B_raw (1 + k (T − T_ref)) = c by linear least squares over a recording of
// stationary units whose temperature changes. Refuses, naming the unit, a
// span under kMinThermalSpan_C. Sets k_per_C of every unit it sees.
void fit_thermal(const Rig& rig, const std::string& recording, Calibration& cal, double t_ref_C = 35.0);

// Bias calibration (Sec. 3.3.1): the mean of the thermally corrected readings
// of units standing still away from other magnets. Refuses a unit whose
// readings vary beyond the noise model (motion, a magnet passing by) and,
// when `cal` already holds an iron calibration, one whose background is not
// uniform across the array (a magnet standing near).
void fit_bias(const Rig& rig, const std::string& recording, Calibration& cal);

// The calibration stage, offline and in the service alike: records each
// reading's noise σ and clipped axes from the raw field (SPEC §1), then
// applies thermal correction, bias removal and the iron map, in place. What
// is left is the partner's magnet plus any change of the uniform background.
// Without a calibration only σ and the clipped axes are set.
// Throws Error when the frame's unit has no calibration.
class FrameCorrector {
 public:
  FrameCorrector(const Rig& rig, const Calibration* cal);
  void apply(UnitFrame& frame) const;

 private:
  const Rig& rig_;
  const Calibration* cal_;
  SensorModel model_;
};

}  // namespace magdot::calibration
