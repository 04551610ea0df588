#include "common/kinematics.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace magdot {

Eigen::Vector3d JointGeometry::centre() const {
  return dof == 1 ? Eigen::Vector3d(-h_mm, D_mm / 2, 0) : Eigen::Vector3d(0, D_mm / 2, -h_mm);
}

Eigen::Matrix3d JointKinematics::hinge_arc(double angle_rad) const {
  return Eigen::AngleAxisd(angle_rad, axis_s1).toRotationMatrix() * zero_R;
}

Pose JointKinematics::hinge_pose(double angle_rad) const {
  const Eigen::Matrix3d arc = hinge_arc(angle_rad);
  const Pose on_arc{arc, centre_s1_mm - arc * centre_s2_mm};
  if (skin_turn == 0.0) return on_arc;
  return {Eigen::AngleAxisd((1.0 + skin_turn) * angle_rad, axis_s1).toRotationMatrix() * zero_R, on_arc.t};
}

double JointKinematics::ball_elevation(const Eigen::Matrix3d& B) const {
  return std::acos(std::clamp((B * limb_axis_s2).z(), -1.0, 1.0));
}

Pose JointKinematics::ball_pose(const Eigen::Matrix3d& B) const {
  const Eigen::Vector3d t = centre_s1_mm - B * centre_s2_mm;
  if (skin_turn == 0.0) return {B, t};
  return {B * Eigen::AngleAxisd(skin_turn * ball_elevation(B), skin_axis_s2).toRotationMatrix(), t};
}

Eigen::Matrix3d JointKinematics::ball_bone(const Eigen::Matrix3d& R12) const {
  // B = R12 exp(−s θ(B) [u]×) by fixed-point iteration: θ moves no more
  // than B does, so each pass shrinks the error by |s| ≤ kMaxSkinTurn.
  Eigen::Matrix3d B = R12;
  if (skin_turn == 0.0) return B;
  double theta = ball_elevation(B);
  for (int i = 0; i < 40; ++i) {
    B = R12 * Eigen::AngleAxisd(-skin_turn * theta, skin_axis_s2).toRotationMatrix();
    const double next = ball_elevation(B);
    if (std::abs(next - theta) < 1e-13) break;
    theta = next;
  }
  return B;
}

Eigen::Matrix<double, 3, 2> JointKinematics::across_limb() const {
  Eigen::Matrix<double, 3, 2> a;
  a.col(0) = limb_axis_s2.unitOrthogonal();
  a.col(1) = limb_axis_s2.cross(a.col(0));
  return a;
}

JointKinematics JointKinematics::moved(const Moves& x) const {
  JointKinematics m = *this;
  if (dof == 1) {
    const Eigen::Vector3d a0 = axis_s1, b0 = zero_R.transpose() * a0;
    const Eigen::Vector3d e1 = a0.unitOrthogonal(), e2 = a0.cross(e1);
    const Eigen::Vector3d f1 = b0.unitOrthogonal(), f2 = b0.cross(f1);
    m.axis_s1 = (a0 + x(0) * e1 + x(1) * e2).normalized();
    const Eigen::Vector3d b = (b0 + x(2) * f1 + x(3) * f2).normalized();
    m.zero_R = Eigen::Quaterniond::FromTwoVectors(zero_R * b, m.axis_s1).toRotationMatrix() * zero_R;
    m.centre_s1_mm = centre_s1_mm + x(4) * e1 + x(5) * e2;
    m.centre_s2_mm = centre_s2_mm + x(6) * f1 + x(7) * f2;
    return m;
  }
  m.centre_s1_mm = centre_s1_mm + x.segment<3>(0);
  m.centre_s2_mm = centre_s2_mm + x.segment<3>(3);
  if (skin_turn != 0.0) {
    const Eigen::Vector3d turn = skin_turn * skin_axis_s2 + across_limb() * x.segment<2>(6);
    m.skin_turn = std::min(turn.norm(), kMaxSkinTurn);
    if (m.skin_turn > 0.0) m.skin_axis_s2 = turn.normalized();
  }
  return m;
}

namespace {
// S2 in S1 at rest (SPEC §2): facing each other D apart.
Eigen::Matrix3d rest_rotation() { return rot_z(180.0); }
}  // namespace

Eigen::Matrix3d JointGeometry::limb_turn() const {
  if (limb_axis.isApprox(Eigen::Vector3d::UnitZ())) return Eigen::Matrix3d::Identity();
  return Eigen::Quaterniond::FromTwoVectors(rest_rotation() * limb_axis, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Pose JointGeometry::skin_turn(const Angles& s) const {
  return {rot_vec(skin_axis.normalized() * deg2rad(skin_slope * s.theta_deg)), Eigen::Vector3d::Zero()};
}

Pose JointGeometry::relative_pose(const Angles& s) const {
  const Eigen::Vector3d rest_t(0, D_mm, 0);
  const Eigen::Vector3d centre = this->centre();
  const Eigen::Matrix3d move =
      dof == 1 ? rot_z(s.theta_deg) : Eigen::Matrix3d(rot_z(s.phi_deg) * rot_y(s.theta_deg) * rot_z(twist_deg) * limb_turn());
  return {move * rest_rotation(), centre + move * (rest_t - centre)};
}

namespace {

Pose read_pose(const YamlContext& y, const YAML::Node& n, const std::string& key,
               const char* pos_name, const char* rpy_name) {
  Pose p;
  if (n[pos_name]) p.t = y.vec3(n[pos_name], key + "." + pos_name);
  if (n[rpy_name]) {
    Eigen::Vector3d rpy = y.vec3(n[rpy_name], key + "." + rpy_name);
    p.R = rot_z(rpy.z()) * rot_y(rpy.y()) * rot_x(rpy.x());
  }
  return p;
}

}  // namespace

std::map<std::string, JointGeometry> default_geometry(const Rig& rig) {
  std::map<std::string, JointGeometry> geometry;
  for (const auto& j : rig.joints) {
    JointGeometry g;
    g.dof = j.dof;
    if (j.limb_axis_in_distal) g.limb_axis = *j.limb_axis_in_distal;
    geometry[j.id] = g;
  }
  return geometry;
}

Body build_body(const Rig& rig, const std::map<std::string, JointGeometry>& geometry) {
  Body body;
  body.geometry = geometry;
  YamlContext y(rig.source);
  const YAML::Node b = rig.document["body"];
  if (!b) {
    if (rig.joints.size() != 1)
      fail(rig.source, 0, "body", "missing: a rig with several joints needs a body section");
    const Joint& j = rig.joints[0];
    body.segments.push_back({"proximal", -1, "", Pose{}, Pose{}, Pose{}});
    BodySegment child{"distal", 0, j.id, Pose{}, Pose{}, Pose{}};
    child.rest_in_parent = geometry.at(j.id).relative_pose({});
    body.segments.push_back(child);
    return body;
  }
  const YAML::Node segs = y.child(b, "segments", "body.segments");
  if (!segs.IsSequence()) y.fail(segs, "body.segments", "expected a list");
  std::map<std::string, int> index;
  for (size_t i = 0; i < segs.size(); ++i) {
    const YAML::Node& n = segs[i];
    const std::string k = "body.segments[" + std::to_string(i) + "]";
    BodySegment s;
    s.id = y.id(y.child(n, "id", k + ".id"), k + ".id");
    if (index.count(s.id)) y.fail(n["id"], k + ".id", "duplicate segment '" + s.id + "'");
    if (n["parent"]) {
      const std::string parent = y.string(n["parent"], k + ".parent");
      if (!index.count(parent)) y.fail(n["parent"], k + ".parent", "unknown or later segment '" + parent + "'");
      s.parent = index[parent];
    } else if (i != 0) {
      y.fail(n, k + ".parent", "missing (only the first segment is the root)");
    }
    s.rest_in_parent = read_pose(y, n, k, "rest_mm", "rest_rpy_deg");
    if (n["joint"]) {
      s.joint = y.string(n["joint"], k + ".joint");
      const Joint* j = rig.find_joint(s.joint);
      if (!j) y.fail(n["joint"], k + ".joint", "unknown joint '" + s.joint + "'");
      if (s.parent < 0) y.fail(n["joint"], k + ".joint", "the root segment has no joint");
      s.proximal_in_parent = read_pose(y, n, k, "proximal_mm", "proximal_rpy_deg");
      // child_in_distal places the child at its rest pose when the joint is at zero.
      const Pose distal_rest = s.proximal_in_parent * geometry.at(s.joint).relative_pose({});
      s.child_in_distal = distal_rest.inverse() * s.rest_in_parent;
    }
    index[s.id] = static_cast<int>(i);
    body.segments.push_back(s);
  }
  for (const auto& j : rig.joints) {
    bool found = false;
    for (const auto& s : body.segments) found |= s.joint == j.id;
    if (!found) fail(rig.source, 0, "body.segments", "no segment is moved by joint '" + j.id + "'");
  }
  return body;
}

std::map<std::string, Pose> Body::unit_poses(const Rig& rig, const Pose& root,
                                             const std::map<std::string, Angles>& states,
                                             const std::map<std::string, Pose>& skin_offsets,
                                             std::map<std::string, Pose>* segment_poses) const {
  std::vector<Pose> world(segments.size());
  std::map<std::string, Pose> units;
  for (size_t i = 0; i < segments.size(); ++i) {
    const BodySegment& s = segments[i];
    if (s.parent < 0) {
      world[i] = root;
    } else if (s.joint.empty()) {
      world[i] = world[s.parent] * s.rest_in_parent;
    } else {
      const Joint& j = *rig.find_joint(s.joint);
      const JointGeometry& g = geometry.at(s.joint);
      const Angles& st = states.at(s.joint);
      const Pose s1 = world[s.parent] * s.proximal_in_parent;
      const Pose bone = s1 * g.relative_pose(st);
      world[i] = bone * s.child_in_distal;
      // The distal unit rides on the skin: it turns with the joint angle and
      // sits off by its remount offset.
      Pose skin = g.skin_turn(st);
      auto off = skin_offsets.find(j.distal);
      if (off != skin_offsets.end()) skin = off->second * skin;
      units[j.proximal] = s1;
      units[j.distal] = bone * skin;
    }
    if (segment_poses) (*segment_poses)[s.id] = world[i];
  }
  return units;
}

std::map<std::string, Angles> Body::joint_angles(const std::map<std::string, Pose>& segment_poses) const {
  auto pose_of = [&](const std::string& id) -> const Pose& {
    auto it = segment_poses.find(id);
    if (it == segment_poses.end()) fail("", 0, "segment", "no pose of segment '" + id + "'");
    return it->second;
  };
  std::map<std::string, Angles> out;
  for (const BodySegment& s : segments) {
    if (s.joint.empty()) continue;
    const Pose s1 = pose_of(segments[static_cast<size_t>(s.parent)].id) * s.proximal_in_parent;
    const Pose bone = pose_of(s.id) * s.child_in_distal.inverse();
    const Eigen::Matrix3d R12 = s1.R.transpose() * bone.R;
    const JointGeometry& g = geometry.at(s.joint);
    if (g.dof == 1) {
      out[s.joint] = {hinge_angle_deg(R12), 0.0};
    } else {
      out[s.joint] = ball_angles_deg(R12 * g.limb_axis);
    }
  }
  return out;
}

}  // namespace magdot
