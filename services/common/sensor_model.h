#pragma once
// The MLX90393 at the settings of the MagDot paper (SPEC §1, paper Sec. 4.2).
// Both the simulator and the tracker's residual weights read these, so the
// noise the tracker assumes is the noise the simulator draws.
#include <Eigen/Core>
#include <cmath>

namespace magdot {

// SPEC §1: T_ref of B_corr = B_raw (1 + k (T − T_ref)); also the room the
// simulator's recordings are made at unless a scenario says otherwise.
inline constexpr double kThermalReference_C = 35.0;

struct SensorModel {
  Eigen::Vector3d resolution_uT{0.150, 0.150, 0.242};  // per LSB
  Eigen::Vector3d range_uT{4920.0, 4920.0, 7930.0};    // readings clip here
  double noise_floor_uT = 0.4;                         // σ = floor + slope·|B|, per axis
  double noise_slope = 0.002;
  double t_ref_C = kThermalReference_C;

  double sigma_uT(double field_magnitude_uT) const {
    return noise_floor_uT + noise_slope * field_magnitude_uT;
  }
  // The largest reading of an axis: the last whole code below the range.
  double full_scale_uT(int axis) const {
    return std::floor(range_uT[axis] / resolution_uT[axis]) * resolution_uT[axis];
  }
  // True when the axis sits at full scale: the reading is clipped.
  bool axis_clipped(const Eigen::Vector3d& b, int axis) const {
    return std::fabs(b[axis]) >= full_scale_uT(axis) - 0.5 * resolution_uT[axis];
  }
};

}  // namespace magdot
