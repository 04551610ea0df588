#include "export/mot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace magdot::exporting {
namespace {

struct Mapping {
  const char* joint;           // the joint's id without its side
  std::vector<const char*> coordinates;  // one (hinge) or three (2-DoF), without the side
};

const std::vector<Mapping>& mappings() {
  static const std::vector<Mapping> m = {
      {"elbow", {"elbow_flex"}},
      {"knee", {"knee_angle"}},
      {"hip", {"hip_flexion", "hip_adduction", "hip_rotation"}},
      {"shoulder", {"arm_flex", "arm_add", "arm_rot"}},
      {"wrist", {"wrist_flex", "wrist_dev", "wrist_rot"}},
  };
  return m;
}

// The mapping of joint `j` and its side ("l" or "r"), or nullptr.
const Mapping* mapping_of(const Joint& j, std::string* side) {
  const std::string& id = j.id;
  if (id.size() < 3 || id[id.size() - 2] != '_' || (id.back() != 'l' && id.back() != 'r')) return nullptr;
  const std::string base = id.substr(0, id.size() - 2);
  for (const auto& m : mappings())
    if (base == m.joint && m.coordinates.size() == (j.dof == 1 ? 1u : 3u)) {
      *side = id.substr(id.size() - 1);
      return &m;
    }
  return nullptr;
}

// OpenSim's axes from the body's: x forward, y up (our z), z right (our −y).
Eigen::Matrix3d to_opensim() {
  Eigen::Matrix3d A;
  A << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  return A;
}

// Body-fixed Z-X-Y angles (°) of R = Rz(a) Rx(b) Ry(c): {a, b, c}.
Eigen::Vector3d zxy_deg(const Eigen::Matrix3d& R) {
  const double b = std::asin(std::clamp(R(2, 1), -1.0, 1.0));
  return {rad2deg(std::atan2(-R(0, 1), R(1, 1))), rad2deg(b), rad2deg(std::atan2(-R(2, 0), R(2, 2)))};
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6f", std::abs(v) < 5e-7 ? 0.0 : v);  // no "-0.000000"
  return b;
}

}  // namespace

std::vector<std::string> mot_columns(const Rig& rig) {
  std::vector<std::string> cols;
  for (const auto& j : rig.joints) {
    std::string side;
    if (const Mapping* m = mapping_of(j, &side)) {
      for (const char* c : m->coordinates) cols.push_back(std::string(c) + "_" + side);
    } else {
      cols.push_back(j.id + "_theta");
      if (j.dof == 2) cols.push_back(j.id + "_phi");
    }
  }
  return cols;
}

std::string mot(const Rig& rig, const Body& body, const Motion& m, const std::string& name) {
  const std::vector<std::string> cols = mot_columns(rig);
  std::ostringstream o;
  o << name << "\nversion=1\nnRows=" << m.frames.size() << "\nnColumns=" << cols.size() + 1
    << "\ninDegrees=yes\nendheader\ntime";
  for (const auto& c : cols) o << "\t" << c;
  o << "\n";
  // Each joint's segment and its parent, for the 2-DoF joints' Z-X-Y angles.
  std::map<std::string, const BodySegment*> moved;
  for (const auto& s : body.segments)
    if (!s.joint.empty()) moved[s.joint] = &s;
  const Eigen::Matrix3d A = to_opensim();
  for (const auto& f : m.frames) {
    o << num(f.t_s);
    for (const auto& j : rig.joints) {
      const Angles& a = f.angles.at(j.id);
      std::string side;
      const Mapping* map = mapping_of(j, &side);
      if (j.dof == 1) {
        o << "\t" << num(a.theta_deg);
        continue;
      }
      if (!map) {
        o << "\t" << num(a.theta_deg) << "\t" << num(a.phi_deg);
        continue;
      }
      const BodySegment& s = *moved.at(j.id);
      const Pose& parent = f.segments.at(body.segments[static_cast<size_t>(s.parent)].id);
      const Eigen::Matrix3d rel = s.rest_in_parent.R.transpose() * parent.R.transpose() * f.segments.at(s.id).R;
      Eigen::Vector3d zxy = zxy_deg(A * rel * A.transpose());
      if (side == "l") zxy.y() = -zxy.y(), zxy.z() = -zxy.z();
      o << "\t" << num(zxy.x()) << "\t" << num(zxy.y()) << "\t" << num(zxy.z());
    }
    o << "\n";
  }
  return o.str();
}

}  // namespace magdot::exporting
