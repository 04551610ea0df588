#include "calibration/thermal_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace magdot::calibration {

namespace {

// An axis's k counts as well determined below this σ (1/°C): a tenth of the
// spread of sensors' sensitivity drift.
constexpr double kWellDetermined_per_C = 5e-5;
// Without three such axes the prior is this wide about zero: far beyond any
// sensor's drift, a tenth of the refusal limit (kMaxK_per_C).
constexpr double kWidePrior_per_C = 5e-3;
// The narrowest prior: the well-determined axes may agree closer than the
// sensors really do.
constexpr double kNarrowestPrior_per_C = 1e-4;

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

ThermalFit::ThermalFit(const Rig& rig, double t_ref_C) : rig_(rig), t_ref_C_(t_ref_C) {}

void ThermalFit::add(const UnitFrame& f) {
  auto& uf = fits_[f.unit];
  uf.resize(rig_.find_unit(f.unit)->sensors_mm.size());
  auto& sp = span_.try_emplace(f.unit, 1e300, -1e300).first->second;
  for (const auto& r : f.readings) {
    sp.first = std::min(sp.first, r.temp_C);
    sp.second = std::max(sp.second, r.temp_C);
    const double sigma = model_.sigma_uT(r.b_uT.norm()), w = 1.0 / (sigma * sigma);
    const double dt = r.temp_C - t_ref_C_;
    const Eigen::Vector3d x(1.0, dt, dt * dt);
    for (int a = 0; a < 3; ++a) {
      uf[r.sensor][a].A += w * x * x.transpose();
      uf[r.sensor][a].b += w * x * r.b_uT[a];
    }
  }
}

// Eq. 15 as a series in ΔT = T − T_ref: B_raw = c / (1 + k ΔT) =
// c − c k ΔT + c k² ΔT² − …, a parabola in T whose regressors carry no
// noise. (A fit against B_raw ΔT, the exact form, is biased where the noise
// is comparable to the reading; a straight line, where the reading is large
// and the curvature shows.)
ThermalFit::AxisK ThermalFit::AxisFit::k() const {
  const Eigen::Vector3d p = A.ldlt().solve(b);  // c, −c k, c k²
  const double c = p[0];
  return {-p[1] / c, std::sqrt(A.inverse()(1, 1)) / std::abs(c)};
}

std::pair<double, double> ThermalFit::prior() const {
  std::vector<double> k;
  for (const auto& [unit, uf] : fits_)
    for (const auto& sensor : uf)
      for (const AxisFit& f : sensor) {
        if (!(f.A.determinant() > 0)) continue;
        const AxisK e = f.k();
        if (std::isfinite(e.k) && e.sigma < kWellDetermined_per_C) k.push_back(e.k);
      }
  if (k.size() < 3) return {0.0, kWidePrior_per_C};
  const double m = median(k);
  std::vector<double> dev;
  for (const double v : k) dev.push_back(std::abs(v - m));
  return {m, std::max(kNarrowestPrior_per_C, 1.4826 * median(dev))};  // the MAD as a σ
}

void ThermalFit::finish(Calibration& cal, const std::string& source) const {
  if (fits_.empty()) fail(source, 0, "", "no frames in the thermal recording");
  const auto [k0, k_sigma] = prior();
  for (const auto& [unit, uf] : fits_) {
    const auto [lo, hi] = span_.at(unit);
    if (hi - lo < kMinThermalSpan_C)
      fail(source, 0, "unit " + unit,
           "temperature spans only " + std::to_string(hi - lo).substr(0, 4) + " °C (thermal calibration needs " +
               std::to_string(kMinThermalSpan_C).substr(0, 3) + " °C or more)");
    std::vector<Eigen::Vector3d> k(uf.size(), Eigen::Vector3d::Zero());
    for (size_t s = 0; s < uf.size(); ++s)
      for (int a = 0; a < 3; ++a) {
        const AxisFit& f = uf[s][a];
        if (!(f.A.determinant() > 0))
          fail(source, 0, "unit " + unit, "sensor " + std::to_string(s) + " has no readings");
        // The data's k and the prior, each by its precision (a reading of
        // exactly zero tells nothing: the prior alone).
        const AxisK e = f.k();
        const double wd = std::isfinite(e.k) && e.sigma > 0 ? 1.0 / (e.sigma * e.sigma) : 0.0;
        const double wp = 1.0 / (k_sigma * k_sigma);
        k[s][a] = wd > 0 ? (wd * e.k + wp * k0) / (wd + wp) : k0;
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
