#pragma once
// Hard- and soft-iron calibration: per sensor, the ellipsoid that the
// (thermally corrected) readings of a unit turned about in a uniform field
// lie on, and the map that turns it into a sphere; then each sensor's scale
// set against the array's, since all of a unit's sensors see that one field
// in every frame. Fed frame by frame: from a recording (fit_iron) or a live
// stream alike.
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/calibration_file.h"
#include "calibration/frame_corrector.h"
#include "common/recording.h"
#include "common/rig.h"

namespace magdot::calibration {

class IronFit {
 public:
  // `cal`: the thermal calibration the readings are corrected with (its
  // bias and iron are not applied); copied.
  IronFit(const Rig& rig, const Calibration& cal);
  IronFit(const IronFit&) = delete;
  IronFit& operator=(const IronFit&) = delete;
  void add(const UnitFrame& raw);
  // Sets soft_iron, hard_iron_uT and iron_fit_rms_pct of every unit added.
  // Refuses (Error naming `source` and the unit) no frames, or frames that
  // do not turn the unit enough to fix an ellipsoid.
  void finish(Calibration& cal, const std::string& source) const;

 private:
  const Rig& rig_;
  Calibration thermal_only_;
  FrameCorrector thermal_;  // corrects with thermal_only_
  FrameCorrector noise_;    // no correction: the readings' σ alone
  // unit → frame → its readings, as they were seen together, with their σ.
  struct Seen {
    int sensor;
    Eigen::Vector3d b_uT;
    double sigma_uT;
  };
  std::map<std::string, std::vector<std::vector<Seen>>> frames_;
};

// The fit over a whole raw recording (SPEC §4 format).
void fit_iron(const Rig& rig, const std::string& recording, Calibration& cal);

}  // namespace magdot::calibration
