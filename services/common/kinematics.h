#pragma once
// Joint and body kinematics: where each unit and body segment is, given the
// joints' angles (SPEC §2 for the canonical rigs). The simulator moves the
// units with it; the body model poses the skeleton with the same code.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/geometry.h"
#include "common/rig.h"

namespace magdot {

// The canonical rigs of SPEC §2. Hinge: axis z through (−h, D/2, 0) in S1,
// S2 at (0, D, 0) with R12 = Rz(180°) at θ = 0. Ball: centre (0, D/2, −h) in
// S1, the same rest pose, and R12 = Rz(φ) Ry(θ) Rz(twist) F Rz(180°), so that the
// limb axis v of S2 (SPEC: v(S1) = R12 v) points at (θ, φ): F (limb_turn) turns
// the limb's rest direction Rz(180°) v onto z, the identity when v = z. A unit
// turned on its segment (v off z) so moves as an unturned one, turned by F.
struct JointGeometry {
  int dof = 1;
  double D_mm = 36.0;
  double h_mm = 25.0;
  double twist_deg = 0.0;
  Eigen::Vector3d limb_axis = Eigen::Vector3d::UnitZ();  // in S2, 2-DoF only
  // Skin deformation: S2 turns by slope·θ about skin_axis (in S2), plus a
  // remount offset drawn by the simulator.
  double skin_slope = 0.0;
  Eigen::Vector3d skin_axis = Eigen::Vector3d::UnitZ();

  // Pose of S2 in S1 for the bone's angles, before skin deformation.
  Pose relative_pose(const Angles& s) const;
  // The distal unit's turn on the skin at those angles (about its origin).
  Pose skin_turn(const Angles& s) const;
  // F above (2-DoF joints).
  Eigen::Matrix3d limb_turn() const;
  // The point the joint turns about, in S1: the hinge axis's (−h, D/2, 0)
  // or the ball's centre (0, D/2, −h).
  Eigen::Vector3d centre() const;
};

// The largest skin turn a joint's model may have (JointKinematics).
inline constexpr double kMaxSkinTurn = 0.3;
// How far a ball joint's limb axis in S2 may lie from the rig's: the unit's
// mounting on the skin turns it (a few degrees).
inline constexpr double kMaxLimbAxisOff_deg = 15.0;

// A joint's kinematics as calibrated from a free motion of it (`magdot
// calibrate joint`): the point it turns about, the same in S1 and in S2, and
// for a hinge its axis, the same in both. The pose of S2 in S1 then follows
// from the joint's rotation alone: a hinge's one angle about the axis, a
// ball joint's rotation about the centre.
struct JointKinematics {
  int dof = 1;
  Eigen::Vector3d centre_s1_mm = Eigen::Vector3d::Zero(), centre_s2_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_s1 = Eigen::Vector3d::UnitZ();      // hinge: unit axis, in S1
  Eigen::Matrix3d zero_R = Eigen::Matrix3d::Identity();    // hinge: R12 at the model's angle 0
  // The distal unit's turn on the skin per radian of the joint's angle
  // (Sec. 3.5.2), 0 for a unit that turns with its bone. Hinge: it turns by
  // (1 + skin_turn) θ about the axis while it rides on the bone's arc, by
  // θ, about the axis's points. Ball: it turns by skin_turn θ about
  // skin_axis_s2, about its own origin, θ the bone's elevation (SPEC §2:
  // the angle of the limb axis limb_axis_s2 from z of S1; the rig's limb
  // axis, taken back through the unit's mounting by `calibrate skin`).
  double skin_turn = 0.0, sigma_skin_turn = 0.0;
  Eigen::Vector3d skin_axis_s2 = Eigen::Vector3d::UnitX(), limb_axis_s2 = Eigen::Vector3d::UnitZ();
  // The fit's: 1σ of the centre (mm, its worst direction) and of the axis
  // (deg), RMS of the poses about the model (mm), frames used.
  double sigma_centre_mm = 0.0, sigma_axis_deg = 0.0, rms_mm = 0.0;
  long frames = 0;

  // Hinge: the pose at the model's angle θ (rad): R12 = exp(((1 + skin_turn)
  // θ) [a]×) zero_R, t12 = c1 − exp(θ [a]×) zero_R c2.
  Pose hinge_pose(double angle_rad) const;
  // Hinge: the bone's part of it, exp(θ [a]×) zero_R: R12 as a unit that
  // turns with its bone would see it, whose SPEC §2 angle is the joint's.
  Eigen::Matrix3d hinge_arc(double angle_rad) const;
  // Ball: the unit's pose for the bone's rotation B (the unit's at the
  // rest pose, turned about the centre): R12 = B exp(skin_turn θ(B)
  // [skin_axis_s2]×), t12 = c1 − B c2.
  Pose ball_pose(const Eigen::Matrix3d& B) const;
  // Ball: θ(B), rad.
  double ball_elevation(const Eigen::Matrix3d& B) const;
  // Ball: the bone's rotation B under the unit's R12 (ball_pose inverted).
  Eigen::Matrix3d ball_bone(const Eigen::Matrix3d& R12) const;
  // Ball: two unit directions across the limb axis, in S2: the skin turn's
  // two components.
  Eigen::Matrix<double, 3, 2> across_limb() const;

  // The model moved by x, the parameters its refinements search
  // (pipeline/joint_refinement.h, tracking/magnet_calibration.h). Hinge: the
  // S1 axis tilted by x0, x1 across it; the S2 axis by x2, x3 (zero_R turned
  // so that it still meets the S1 axis); the points on them moved across
  // their axes by x4, x5 (S1) and x6, x7 (S2), mm. Ball: its centre moved by
  // x0..x2 in S1 and x3..x5 in S2 (mm); its skin turn's vector by x6, x7
  // across the limb (per radian).
  using Moves = Eigen::Matrix<double, 8, 1>;
  JointKinematics moved(const Moves& x) const;
  // How many of those move the model: 8, or 6 for a ball joint that keeps
  // no skin turn.
  int moves() const { return dof == 2 && skin_turn == 0.0 ? 6 : 8; }
};

// A body: segments in a tree, linked by joints (each with its own pair of
// units) or rigidly. Read from the rig's `body` key; a rig without one is a
// single joint whose proximal unit is the root.
struct BodySegment {
  std::string id;
  int parent = -1;           // index into segments
  std::string joint;         // empty for a rigid link or the root
  Pose rest_in_parent;       // rigid offset, or the child frame at the joint's zero pose
  Pose proximal_in_parent;   // joint only: S1 in the parent segment
  Pose child_in_distal;      // joint only: derived from the rest pose
};

struct Body {
  std::vector<BodySegment> segments;  // parents before children
  std::map<std::string, JointGeometry> geometry;
  // Per frame: the world pose of every unit, keyed by unit id.
  std::map<std::string, Pose> unit_poses(const Rig& rig, const Pose& root,
                                         const std::map<std::string, Angles>& states,
                                         const std::map<std::string, Pose>& skin_offsets,
                                         std::map<std::string, Pose>* segment_poses = nullptr) const;
  // The inverse: every joint's angles (SPEC §2) from the segments' poses
  // in one frame (those unit_poses gives, without skin). Throws Error
  // naming the segment when one is missing.
  std::map<std::string, Angles> joint_angles(const std::map<std::string, Pose>& segment_poses) const;
};

Body build_body(const Rig& rig, const std::map<std::string, JointGeometry>& geometry);

// Every joint of the rig at the canonical placement of SPEC §2 (D 36 mm,
// h 25 mm), with its degrees of freedom and limb axis from the rig.
std::map<std::string, JointGeometry> default_geometry(const Rig& rig);

}  // namespace magdot
