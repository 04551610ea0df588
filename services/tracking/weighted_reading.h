#pragma once
// One calibrated reading as the cost functions take it.
#include <Eigen/Core>
#include <vector>

namespace magdot::tracking {

// One calibrated reading with the weight of each axis (1/σ, 0 when clipped).
struct WeightedReading {
  Eigen::Vector3d sensor_mm;
  Eigen::Vector3d b_uT;
  Eigen::Vector3d inv_sigma;
};

// The reading axes that carry information (a clipped axis has weight 0).
inline int active_axes(const std::vector<WeightedReading>& a) {
  int n = 0;
  for (const auto& r : a) n += static_cast<int>((r.inv_sigma.array() > 0).count());
  return n;
}

}  // namespace magdot::tracking
