#include "calibration/thermal_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace magdot::calibration {

ThermalFit::ThermalFit(const Rig& rig, double t_ref_C) : rig_(rig), t_ref_C_(t_ref_C) {}

void ThermalFit::add(const UnitFrame& f) {
  auto& uf = fits_[f.unit];
  uf.resize(rig_.find_unit(f.unit)->sensors_mm.size());
  auto& sp = span_.try_emplace(f.unit, 1e300, -1e300).first->second;
  for (const auto& r : f.readings) {
    sp.first = std::min(sp.first, r.temp_C);
    sp.second = std::max(sp.second, r.temp_C);
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector2d x(1.0, -r.b_uT[a] * (r.temp_C - t_ref_C_));
      uf[r.sensor][a].A += x * x.transpose();
      uf[r.sensor][a].b += x * r.b_uT[a];
    }
  }
}

void ThermalFit::finish(Calibration& cal, const std::string& source) const {
  if (fits_.empty()) fail(source, 0, "", "no frames in the thermal recording");
  for (const auto& [unit, uf] : fits_) {
    const auto [lo, hi] = span_.at(unit);
    if (hi - lo < kMinThermalSpan_C)
      fail(source, 0, "unit " + unit,
           "temperature spans only " + std::to_string(hi - lo).substr(0, 4) + " °C (thermal calibration needs " +
               std::to_string(kMinThermalSpan_C).substr(0, 3) + " °C or more)");
    std::vector<Eigen::Vector3d> k(uf.size(), Eigen::Vector3d::Zero());
    for (size_t s = 0; s < uf.size(); ++s)
      for (int a = 0; a < 3; ++a) {
        const Eigen::Vector2d sol = uf[s][a].A.ldlt().solve(uf[s][a].b);
        if (!std::isfinite(sol[1])) fail(source, 0, "unit " + unit, "sensor " + std::to_string(s) + " has no readings");
        k[s][a] = sol[1];
      }
    UnitCalibration& u = cal.units[unit];
    u.k_per_C = k;
    u.t_ref_C = t_ref_C_;
  }
}

void fit_thermal(const Rig& rig, const std::string& recording, Calibration& cal, double t_ref_C) {
  ThermalFit fit(rig, t_ref_C);
  for_each_frame(recording, &rig, [&](const UnitFrame& f) { fit.add(f); });
  fit.finish(cal, recording);
}

}  // namespace magdot::calibration
