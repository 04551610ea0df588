#include "calibration/frame_corrector.h"

#include "common/error.h"

namespace magdot::calibration {

double thermal_factor(const UnitCalibration& u, int sensor, int axis, double temp_C) {
  if (!u.k_per_C) return 1.0;
  return 1.0 + (*u.k_per_C)[sensor][axis] * (temp_C - u.t_ref_C);
}

FrameCorrector::FrameCorrector(const Rig&, const Calibration* cal) : cal_(cal) {}

void FrameCorrector::apply(UnitFrame& frame) const {
  for (auto& r : frame.readings) {
    r.sigma_uT = model_.sigma_uT(r.b_uT.norm());
    r.clipped_axes = 0;
    for (int a = 0; a < 3; ++a)
      if (model_.axis_clipped(r.b_uT, a)) r.clipped_axes |= static_cast<uint8_t>(1u << a);
  }
  if (!cal_) return;
  const auto it = cal_->units.find(frame.unit);
  if (it == cal_->units.end())
    fail(cal_->source, 0, "units." + frame.unit, "the recording's unit '" + frame.unit + "' is not calibrated");
  const UnitCalibration& u = it->second;
  for (auto& r : frame.readings) {
    for (int a = 0; a < 3; ++a) r.b_uT[a] *= thermal_factor(u, r.sensor, a, r.temp_C);
    if (u.bias_uT) r.b_uT -= (*u.bias_uT)[r.sensor];
    if (u.soft_iron)
      r.b_uT = (*u.soft_iron)[r.sensor] * (u.bias_uT ? r.b_uT : Eigen::Vector3d(r.b_uT - u.hard_iron_uT[r.sensor]));
  }
}

}  // namespace magdot::calibration
