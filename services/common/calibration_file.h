#pragma once
// The calibration of a whole rig: one versioned YAML file, merged by each
// calibration step (thermal, then bias, ...). Shown by `magdot calibrate show`.
// A document the stages meet through: the calibration library writes it,
// the calibration and tracking services read it (the latter from the
// magdot/calibration topic), neither knowing the other.
#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/kinematics.h"
#include "common/rig.h"
#include "common/sensor_model.h"

namespace magdot::calibration {

constexpr int kCalibrationVersion = 1;

struct UnitCalibration {
  // Sec. 3.4, Eq. 15: B_corr = B_raw (1 + k (T − T_ref)), k per sensor and axis.
  std::optional<std::vector<Eigen::Vector3d>> k_per_C;
  double t_ref_C = kThermalReference_C;
  // Sec. 3.3.1: the thermally corrected field of the unit alone (its own
  // magnet, offsets and the background G0), removed from every reading.
  std::optional<std::vector<Eigen::Vector3d>> bias_uT;
  double bias_temp_C = 0.0;
  // Iron: the ellipsoid of the readings of the unit turned about in a uniform
  // field. soft_iron maps it onto a sphere (determinant 1: the common scale
  // is not observable), and `calibrate joint --fit-magnets` turns it back by
  // its sensor's turn on the board (tracking/sensor_turn_residual.h);
  // hard_iron_uT is its centre. Applied after bias removal as
  // B = S (B − bias), or S (B − hard_iron) without a bias.
  std::optional<std::vector<Eigen::Matrix3d>> soft_iron;
  std::vector<Eigen::Vector3d> hard_iron_uT;
  double iron_fit_rms_pct = 0.0;  // radial residual of the fit, % of the radius
  // The unit's magnet as fitted (`calibrate joint`): its moment vector in the
  // unit's frame (A·m²), in place of the rig's moment and direction, and its
  // centre (mm) in place of the rig's.
  std::optional<Eigen::Vector3d> magnet_moment_Am2;
  std::optional<Eigen::Vector3d> magnet_position_mm;

  // How many sensors each calibrated step covers.
  std::vector<size_t> sensor_counts() const;
};

// Skin deformation (Sec. 3.5.2): the units slide and turn on the skin as the
// joint moves, so the measured θ is off by a bias and a scale, fitted from a
// hold at the zero pose and a hold at a known landmark angle.
struct SkinCorrection {
  double zero_deg = 0.0;  // measured θ at the zero pose
  double scale = 1.0;     // true degrees per measured degree
  double landmark_deg = 0.0;
  // A 2-DoF joint: at the zero pose θ is the size of the limb's tilt, and
  // a unit that sits tilted on the skin tilts the limb's direction, which
  // no shift of θ undoes. So the hold's R12 gives the unit's mounting,
  // E = R_restᵀ R12 there (R_rest: SPEC §2's θ = 0), and every R12 is taken
  // as R12 Eᵀ before its angles; θ is then scaled (zero_deg 0), and φ less
  // phi_zero_deg, its offset at a landmark hold of known φ.
  std::optional<Eigen::Matrix3d> mount_R;
  double phi_zero_deg = 0.0;
  std::optional<double> landmark_phi_deg;
  double theta_deg(double measured) const { return (measured - zero_deg) * scale; }
  // The corrected angles of an estimate of `joint` (its R12 and angles).
  Angles correct(const Joint& joint, const Eigen::Matrix3d& R12, const Angles& measured) const;
};

struct Calibration {
  std::string source;
  std::map<std::string, UnitCalibration> units;
  std::map<std::string, SkinCorrection> joints;              // skin, per joint
  std::map<std::string, JointKinematics> joint_models;       // kinematics, per joint

  // Checks the calibration against the rig: every unit and joint it names
  // exists, with the same number of sensors. Throws Error naming the key.
  void check_against(const Rig& rig) const;
  // The unit's absolute background at its bias recording (its frame, µT),
  // when both bias and iron are calibrated: the reference the tracker's
  // interference test compares the live backgrounds with.
  std::optional<Eigen::Vector3d> background_reference(const std::string& unit) const;
  // The rig with each fitted magnet in place of the rig's.
  Rig with_magnets(const Rig& rig) const;
};

Calibration load_calibration(const std::string& path);
// The same from text (as carried by the `magdot/calibration` topic), `name`
// standing for the file in messages.
Calibration parse_calibration(const std::string& text, const std::string& name);
Calibration parse_calibration(const YAML::Node& root, const std::string& name);
// The file's text; save_calibration writes it.
std::string calibration_yaml(const Calibration& cal);
void save_calibration(const Calibration& cal, const std::string& path);
std::string describe(const Calibration& cal);

}  // namespace magdot::calibration
