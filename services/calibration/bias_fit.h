#pragma once
// Bias calibration (MagDot paper Sec. 3.3.1), fed frame by frame: from a
// recording (fit_bias) or a live stream alike.
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/calibration_file.h"
#include "common/recording.h"
#include "common/rig.h"
#include "common/sensor_model.h"

namespace magdot::calibration {

// The mean of the thermally corrected readings of units standing still away
// from other magnets: the unit's own magnet, offsets and the background.
class BiasFit {
 public:
  // `cal`: the thermal calibration the readings are corrected with, and the
  // iron calibration (if any) the uniformity check uses; copied.
  BiasFit(const Rig& rig, const Calibration& cal);
  void add(const UnitFrame& raw);
  // Sets bias_uT and bias_temp_C of every unit added. Refuses (Error naming
  // `source` and the unit) fewer than 10 frames, a unit whose readings vary
  // beyond the noise model (motion, a magnet passing by) and, when `cal`
  // holds an iron calibration, one whose background is not uniform across
  // the array (a magnet standing near).
  void finish(Calibration& cal, const std::string& source) const;

 private:
  struct Sums {
    std::vector<Eigen::Vector3d> sum, sq;
    double temp = 0;
    long n = 0;
  };

  const Rig& rig_;
  const Calibration thermal_;
  const SensorModel model_;
  std::map<std::string, Sums> sums_;
};

// The fit over a whole raw recording (SPEC §4 format).
void fit_bias(const Rig& rig, const std::string& recording, Calibration& cal);

}  // namespace magdot::calibration
