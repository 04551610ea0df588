#include "calibration/bias_fit.h"

#include <algorithm>
#include <cmath>

#include "calibration/frame_corrector.h"
#include "common/error.h"

namespace magdot::calibration {
namespace {

// With an iron calibration at hand, its hard-iron centres are the unit's own
// field without any background; what the bias adds to them is the background
// alone, which must be uniform across the array (to the gain errors of a
// 50 µT field). A magnet nearby shows as a field varying across the array.
constexpr double kMaxBackgroundNonUniformity_uT = 8.0;

void check_no_magnet_near(const std::string& source, const std::string& unit, const UnitCalibration& u,
                          const std::vector<Eigen::Vector3d>& mean) {
  if (!u.soft_iron || u.hard_iron_uT.size() != mean.size()) return;
  Eigen::Vector3d avg = Eigen::Vector3d::Zero();
  for (size_t s = 0; s < mean.size(); ++s) avg += (mean[s] - u.hard_iron_uT[s]) / mean.size();
  double dev2 = 0;
  for (size_t s = 0; s < mean.size(); ++s) dev2 += (mean[s] - u.hard_iron_uT[s] - avg).squaredNorm() / mean.size();
  if (std::sqrt(dev2) > kMaxBackgroundNonUniformity_uT)
    fail(source, 0, "unit " + unit,
         "the background varies by " + std::to_string(std::sqrt(dev2)).substr(0, 5) +
             " µT across the array: a magnet is near; record the bias 1 m from other magnets");
}

}  // namespace

BiasFit::BiasFit(const Rig& rig, const Calibration& cal) : rig_(rig), thermal_(cal) {}

void BiasFit::add(const UnitFrame& f) {
  Sums& a = sums_[f.unit];
  const size_t ns = rig_.find_unit(f.unit)->sensors_mm.size();
  a.sum.resize(ns, Eigen::Vector3d::Zero());
  a.sq.resize(ns, Eigen::Vector3d::Zero());
  const auto it = thermal_.units.find(f.unit);
  for (const auto& r : f.readings) {
    Eigen::Vector3d b = r.b_uT;
    if (it != thermal_.units.end())
      for (int x = 0; x < 3; ++x) b[x] *= thermal_factor(it->second, r.sensor, x, r.temp_C);
    a.sum[r.sensor] += b;
    a.sq[r.sensor] += b.cwiseProduct(b);
    a.temp += r.temp_C / f.readings.size();
  }
  ++a.n;
}

void BiasFit::finish(Calibration& cal, const std::string& source) const {
  if (sums_.empty()) fail(source, 0, "", "no frames in the bias recording");
  for (const auto& [unit, a] : sums_) {
    if (a.n < 10) fail(source, 0, "unit " + unit, "only " + std::to_string(a.n) + " frames (bias needs 10 or more)");
    std::vector<Eigen::Vector3d> mean(a.sum.size());
    for (size_t s = 0; s < a.sum.size(); ++s) {
      mean[s] = a.sum[s] / a.n;
      const double sigma = model_.sigma_uT(mean[s].norm());
      for (int x = 0; x < 3; ++x) {
        const double var = std::max(0.0, a.sq[s][x] / a.n - mean[s][x] * mean[s][x]);
        // A unit that moved, or a magnet that passed, spreads the readings
        // far beyond the sensor noise.
        if (std::sqrt(var) > 3.0 * sigma)
          fail(source, 0, "unit " + unit,
               "sensor " + std::to_string(s) + " varies by " + std::to_string(std::sqrt(var)).substr(0, 6) +
                   " µT (noise " + std::to_string(sigma).substr(0, 4) +
                   " µT): the unit moved or a magnet was near; record the bias again");
      }
    }
    UnitCalibration& u = cal.units[unit];
    check_no_magnet_near(source, unit, u, mean);
    u.bias_uT = mean;
    u.bias_temp_C = a.temp / a.n;
  }
}

void fit_bias(const Rig& rig, const std::string& recording, Calibration& cal) {
  BiasFit fit(rig, cal);
  for_each_frame(recording, &rig, [&](const UnitFrame& f) { fit.add(f); });
  fit.finish(cal, recording);
}

}  // namespace magdot::calibration
