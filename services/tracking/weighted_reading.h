#pragma once
// One calibrated reading as the cost functions take it.
#include <Eigen/Core>

namespace magdot::tracking {

// One calibrated reading with the weight of each axis (1/σ, 0 when clipped).
struct WeightedReading {
  Eigen::Vector3d sensor_mm;
  Eigen::Vector3d b_uT;
  Eigen::Vector3d inv_sigma;
};

}  // namespace magdot::tracking
