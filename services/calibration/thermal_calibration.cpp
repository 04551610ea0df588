#include "calibration/thermal_calibration.h"

#include <Eigen/Dense>
#include <cmath>
#include <map>

#include "common/error.h"
#include "common/sensor_model.h"

namespace magdot::calibration {
namespace {

// Sums of the 2×2 normal equations of B_raw = c − k·B_raw·(T − T_ref), per axis.
struct AxisFit {
  Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  void add(double raw, double dT) {
    const Eigen::Vector2d x(1.0, -raw * dT);
    A += x * x.transpose();
    b += x * raw;
  }
};

double correction(const UnitCalibration& u, int sensor, int axis, double temp_C) {
  if (!u.k_per_C) return 1.0;
  return 1.0 + (*u.k_per_C)[sensor][axis] * (temp_C - u.t_ref_C);
}

// With an iron calibration at hand, its hard-iron centres are the unit's own
// field without any background; what the bias adds to them is the background
// alone, which must be uniform across the array (to the gain errors of a
// 50 µT field). A magnet nearby shows as a field varying across the array.
constexpr double kMaxBackgroundNonUniformity_uT = 8.0;

void check_no_magnet_near(const std::string& recording, const std::string& unit, const UnitCalibration& u,
                          const std::vector<Eigen::Vector3d>& mean) {
  if (!u.soft_iron || u.hard_iron_uT.size() != mean.size()) return;
  Eigen::Vector3d avg = Eigen::Vector3d::Zero();
  for (size_t s = 0; s < mean.size(); ++s) avg += (mean[s] - u.hard_iron_uT[s]) / mean.size();
  double dev2 = 0;
  for (size_t s = 0; s < mean.size(); ++s) dev2 += (mean[s] - u.hard_iron_uT[s] - avg).squaredNorm() / mean.size();
  if (std::sqrt(dev2) > kMaxBackgroundNonUniformity_uT)
    fail(recording, 0, "unit " + unit,
         "the background varies by " + std::to_string(std::sqrt(dev2)).substr(0, 5) +
             " µT across the array: a magnet is near; record the bias 1 m from other magnets");
}

}  // namespace

void fit_thermal(const Rig& rig, const std::string& recording, Calibration& cal, double t_ref_C) {
  RawRecordingReader reader(recording, &rig);
  std::map<std::string, std::vector<std::array<AxisFit, 3>>> fits;
  std::map<std::string, std::pair<double, double>> span;
  UnitFrame f;
  while (reader.next(f)) {
    auto& uf = fits[f.unit];
    uf.resize(rig.find_unit(f.unit)->sensors_mm.size());
    auto& sp = span.try_emplace(f.unit, 1e300, -1e300).first->second;
    for (const auto& r : f.readings) {
      sp.first = std::min(sp.first, r.temp_C);
      sp.second = std::max(sp.second, r.temp_C);
      for (int a = 0; a < 3; ++a) uf[r.sensor][a].add(r.b_uT[a], r.temp_C - t_ref_C);
    }
  }
  if (fits.empty()) fail(recording, 0, "", "no frames in the thermal recording");
  for (const auto& [unit, uf] : fits) {
    const auto [lo, hi] = span[unit];
    if (hi - lo < kMinThermalSpan_C)
      fail(recording, 0, "unit " + unit,
           "temperature spans only " + std::to_string(hi - lo).substr(0, 4) + " °C (thermal calibration needs " +
               std::to_string(kMinThermalSpan_C).substr(0, 3) + " °C or more)");
    std::vector<Eigen::Vector3d> k(uf.size(), Eigen::Vector3d::Zero());
    for (size_t s = 0; s < uf.size(); ++s)
      for (int a = 0; a < 3; ++a) {
        const Eigen::Vector2d sol = uf[s][a].A.ldlt().solve(uf[s][a].b);
        if (!std::isfinite(sol[1])) fail(recording, 0, "unit " + unit, "sensor " + std::to_string(s) + " has no readings");
        k[s][a] = sol[1];
      }
    UnitCalibration& u = cal.units[unit];
    u.k_per_C = k;
    u.t_ref_C = t_ref_C;
  }
}

void fit_bias(const Rig& rig, const std::string& recording, Calibration& cal) {
  RawRecordingReader reader(recording, &rig);
  const SensorModel model;
  struct Acc {
    std::vector<Eigen::Vector3d> sum, sq;
    double temp = 0;
    long n = 0;
  };
  std::map<std::string, Acc> acc;
  UnitFrame f;
  while (reader.next(f)) {
    Acc& a = acc[f.unit];
    const size_t ns = rig.find_unit(f.unit)->sensors_mm.size();
    a.sum.resize(ns, Eigen::Vector3d::Zero());
    a.sq.resize(ns, Eigen::Vector3d::Zero());
    const auto it = cal.units.find(f.unit);
    for (const auto& r : f.readings) {
      Eigen::Vector3d b = r.b_uT;
      if (it != cal.units.end())
        for (int x = 0; x < 3; ++x) b[x] *= correction(it->second, r.sensor, x, r.temp_C);
      a.sum[r.sensor] += b;
      a.sq[r.sensor] += b.cwiseProduct(b);
      a.temp += r.temp_C / f.readings.size();
    }
    ++a.n;
  }
  if (acc.empty()) fail(recording, 0, "", "no frames in the bias recording");
  for (auto& [unit, a] : acc) {
    if (a.n < 10) fail(recording, 0, "unit " + unit, "only " + std::to_string(a.n) + " frames (bias needs 10 or more)");
    std::vector<Eigen::Vector3d> mean(a.sum.size());
    for (size_t s = 0; s < a.sum.size(); ++s) {
      mean[s] = a.sum[s] / a.n;
      const double sigma = model.sigma_uT(mean[s].norm());
      for (int x = 0; x < 3; ++x) {
        const double var = std::max(0.0, a.sq[s][x] / a.n - mean[s][x] * mean[s][x]);
        // A unit that moved, or a magnet that passed, spreads the readings
        // far beyond the sensor noise.
        if (std::sqrt(var) > 3.0 * sigma)
          fail(recording, 0, "unit " + unit,
               "sensor " + std::to_string(s) + " varies by " + std::to_string(std::sqrt(var)).substr(0, 6) +
                   " µT (noise " + std::to_string(sigma).substr(0, 4) +
                   " µT): the unit moved or a magnet was near; record the bias again");
      }
    }
    UnitCalibration& u = cal.units[unit];
    check_no_magnet_near(recording, unit, u, mean);
    u.bias_uT = mean;
    u.bias_temp_C = a.temp / a.n;
  }
}

FrameCorrector::FrameCorrector(const Rig& rig, const Calibration* cal) : rig_(rig), cal_(cal) {}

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
    for (int a = 0; a < 3; ++a) r.b_uT[a] *= correction(u, r.sensor, a, r.temp_C);
    if (u.bias_uT) r.b_uT -= (*u.bias_uT)[r.sensor];
    if (u.soft_iron)
      r.b_uT = (*u.soft_iron)[r.sensor] * (u.bias_uT ? r.b_uT : Eigen::Vector3d(r.b_uT - u.hard_iron_uT[r.sensor]));
  }
}

}  // namespace magdot::calibration
