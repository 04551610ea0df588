#pragma once
// Thermal calibration (MagDot paper Sec. 3.4, Eq. 14–15), fed frame by
// frame: from a recording (fit_thermal) or a live stream alike.
#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "common/calibration_file.h"
#include "common/recording.h"
#include "common/rig.h"
#include "common/sensor_model.h"

namespace magdot::calibration {

constexpr double kMinThermalSpan_C = 3.0;

// Per sensor and axis, fits k and the constant field c of
// B_raw (1 + k (T − T_ref)) = c by weighted least squares (σ of the sensor
// model) over raw frames of stationary units whose temperature changes.
// An axis that reads near zero shows little of its k: every k has the prior
// of the well-determined ones (their median and spread, empirical Bayes),
// which decides the ill-determined ones and leaves the others as their data
// say.
class ThermalFit {
 public:
  explicit ThermalFit(const Rig& rig, double t_ref_C = kThermalReference_C);
  void add(const UnitFrame& raw);
  // Sets k_per_C of every unit added. Refuses (Error naming `source` and
  // the unit) no frames, a sensor without readings, or a span under
  // kMinThermalSpan_C.
  void finish(Calibration& cal, const std::string& source) const;

 private:
  struct AxisK {
    double k, sigma;  // 1/°C
  };
  // Sums of the weighted 3×3 normal equations of the parabola
  // B_raw = c − c k ΔT + c k² ΔT² (ΔT = T − T_ref), per axis.
  struct AxisFit {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    AxisK k() const;
  };
  // The prior of every k: mean and σ (1/°C).
  std::pair<double, double> prior() const;

  const Rig& rig_;
  SensorModel model_;
  double t_ref_C_;
  std::map<std::string, std::vector<std::array<AxisFit, 3>>> fits_;
  std::map<std::string, std::pair<double, double>> span_;  // lowest, highest °C
};

// The fit over a whole raw recording (SPEC §4 format).
void fit_thermal(const Rig& rig, const std::string& recording, Calibration& cal, double t_ref_C = kThermalReference_C);

}  // namespace magdot::calibration
