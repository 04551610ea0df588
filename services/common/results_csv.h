#pragma once
// Readers for the result files of SPEC §4: joint angles (and ground truth
// angles), and magnet poses.
#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/csv.h"
#include "common/geometry.h"

namespace magdot {

struct AngleRow {
  double t_s;
  std::string joint;
  double theta_deg;
  std::optional<double> phi_deg;  // empty for 1-DoF joints
  long line;
  // From the columns sigma_theta_deg / sigma_phi_deg where the file has them.
  std::optional<double> sigma_theta_deg = std::nullopt, sigma_phi_deg = std::nullopt;
};
std::vector<AngleRow> read_angles(const std::string& path);

// The joint angles CSV of `magdot replay` and of the live stream
// (`magdot echo magdot/joint_angles`): t_s,joint,theta_deg,phi_deg,
// sigma_theta_deg,sigma_phi_deg,quality,chi2_per_dof,field_mismatch_uT.
// phi and its sigma are blank for 1-DoF joints, NaN figures blank.
class AnglesCsvWriter {
 public:
  explicit AnglesCsvWriter(const std::string& path);
  void row(double t_s, const std::string& joint, int dof, double theta_deg, double phi_deg, double sigma_theta_deg,
           double sigma_phi_deg, unsigned long quality, double chi2_per_dof, double field_mismatch_uT);
  void close() { out_.close(); }

 private:
  CsvWriter out_;
};

struct PoseRow {
  double t_s;
  std::string observer, target;
  Eigen::Vector3d position_mm, moment_dir;
  long line;
};
std::vector<PoseRow> read_poses(const std::string& path);

// A recorded skeleton (`magdot echo magdot/skeleton`:
// t_s,body,segment,x_mm,y_mm,z_mm,qw,qx,qy,qz), frame by frame: the rows of
// one t_s, each segment's pose. With `segments`, a row of another segment
// is refused and every frame must hold them all. Throws Error naming file,
// line and column: time going back, a second body, a segment twice in a
// frame, a quaternion not of unit length, a segment missing.
struct SkeletonFrameRows {
  double t_s = 0.0;
  long line = 0;  // the frame's first row
  std::map<std::string, Pose> segments;
};
std::vector<SkeletonFrameRows> read_skeleton(const std::string& path, const std::vector<std::string>* segments = nullptr);

}  // namespace magdot
