#pragma once
// Magnet localisation (MagDot paper Sec. 3.3, Eq. 13): the partner's magnet as
// a point dipole plus a uniform background field, fitted to one unit's
// calibrated readings by Ceres Levenberg–Marquardt, residuals weighted by the
// SPEC noise model.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "common/recording.h"
#include "common/rig.h"
#include "common/sensor_model.h"
#include "tracking/weighted_reading.h"

namespace magdot::tracking {

struct MagnetEstimate {
  Eigen::Vector3d position_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment_dir = Eigen::Vector3d::UnitZ();
  double moment_Am2 = 0.0;
  Eigen::Vector3d background_uT = Eigen::Vector3d::Zero();
  Eigen::Matrix3d position_cov_mm2 = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d direction_cov = Eigen::Matrix3d::Zero();
  double chi2 = 0.0;           // Σ weighted residual²
  int dof = 0;                 // residual count − parameter count
  double residual_uT = 0.0;    // RMS unweighted residual
  int iterations = 0;
  bool global_start = false;   // this frame needed the global search
};

// The magnet's moment magnitude: the rig's value, or fitted with the rest (paper).
enum class Moment { kFixed, kFree };
// The field model of a magnet: the paper's dipole, or with the octupole of the
// rig's cylinder added.
enum class FieldModel { kDipole, kOctupole };

// The solver of the warm per-frame solves (the localisation, the free joint
// solve, the constrained one): the fixed-size Levenberg–Marquardt
// (levenberg_marquardt.h), or Ceres' (the same steps, with Ceres' per-solve
// set-up). The global start and calibration always use Ceres.
enum class FrameSolver { kFixedSize, kCeres };

struct LocalizerOptions {
  Moment moment = Moment::kFixed;
  FieldModel field = FieldModel::kDipole;
  double lost_chi2_per_dof = 4.0;  // beyond this the track is lost: start globally
  int max_iterations = 30;
  FrameSolver frame_solver = FrameSolver::kFixedSize;
  // Stopping rules of the localiser's refinement and of the joint solves,
  // free and constrained (relative fall of the cost, relative step); warm starts are within a
  // frame's motion, and tighter tolerances only spend time.
  double localisation_function_tolerance = 1e-6;
  double joint_function_tolerance = 1e-8;
  double parameter_tolerance = 1e-8;
  // The joint tracker: constrain the pose to the joint's calibrated
  // kinematics where the calibration holds them (false: the free solve).
  bool joint_model = true;
};

class MagnetLocalizer {
 public:
  MagnetLocalizer(const Magnet& partner_magnet, LocalizerOptions options = {});
  // Fits the magnet; warm-starts from the previous frame unless the track was
  // lost or this is the first frame. Returns nullopt when too few axes remain.
  std::optional<MagnetEstimate> solve(const std::vector<WeightedReading>& readings);
  void reset() { previous_.reset(); }

 private:
  // The best few grid points, each with the moment and background solved.
  std::vector<MagnetEstimate> global_start(const std::vector<WeightedReading>& readings) const;
  // The global start refined: the localisation without any prior.
  MagnetEstimate global_solve(const std::vector<WeightedReading>& readings) const;
  MagnetEstimate refine(const std::vector<WeightedReading>& readings, const MagnetEstimate& start,
                        FrameSolver solver) const;

  double octupole() const { return opt_.field == FieldModel::kOctupole ? magnet_.octupole_mm2() : 0.0; }

  Magnet magnet_;
  LocalizerOptions opt_;
  std::optional<MagnetEstimate> previous_;
};

// The p-quantile of the χ² distribution with `dof` degrees of freedom
// (Wilson–Hilferty), for p in [0.9, 0.9999].
double chi2_quantile(int dof, double p);

// Readings of a calibrated frame, weighted per SPEC §1 by the σ the
// calibration stage recorded from the whole field each sensor saw; clipped
// axes get weight 0.
std::vector<WeightedReading> weigh_readings(const Unit& unit, const UnitFrame& calibrated);
// The same into `out`, its storage reused (no allocation once it has grown).
void weigh_readings(const Unit& unit, const UnitFrame& calibrated, std::vector<WeightedReading>& out);

}  // namespace magdot::tracking
