#include "ros2/urdf.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace magdot::ros2 {
namespace {

constexpr double kBoneRadius_m = 0.02;
constexpr double kLeafRadius_m = 0.03;

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", std::abs(v) < 1e-12 ? 0.0 : v);  // no "-0"
  return b;
}

std::string origin(const Pose& p) {
  const Eigen::Vector3d rpy = rpy_deg(p.R);
  return "<origin xyz=\"" + num(p.t.x() * 1e-3) + " " + num(p.t.y() * 1e-3) + " " + num(p.t.z() * 1e-3) +
         "\" rpy=\"" + num(deg2rad(rpy.x())) + " " + num(deg2rad(rpy.y())) + " " + num(deg2rad(rpy.z())) + "\"/>";
}

}  // namespace

std::string urdf(const RobotModel& m) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n"
    << "<!-- MagDot body model " << m.name << ": generated from the rig's body (docs/formats.md) -->\n"
    << "<robot name=\"" << m.name << "\">\n";
  for (const auto& l : m.links) {
    o << "  <link name=\"" << l << "\"";
    auto bones = m.bones_mm.find(l);
    const bool segment = std::none_of(m.joints.begin(), m.joints.end(),
                                      [&](const RobotJoint& j) { return j.revolute && j.child == l; });
    if (!segment) {
      o << "/>\n";
      continue;
    }
    o << ">\n";
    if (bones == m.bones_mm.end()) {
      o << "    <visual><geometry><sphere radius=\"" << num(kLeafRadius_m) << "\"/></geometry></visual>\n";
    } else {
      for (const Eigen::Vector3d& b : bones->second) {
        if (b.norm() < 1e-9) continue;
        const Pose mid{Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), b).toRotationMatrix(), b / 2};
        o << "    <visual>" << origin(mid) << "<geometry><cylinder radius=\"" << num(kBoneRadius_m) << "\" length=\""
          << num(b.norm() * 1e-3) << "\"/></geometry></visual>\n";
      }
    }
    o << "  </link>\n";
  }
  for (const auto& j : m.joints) {
    o << "  <joint name=\"" << j.name << "\" type=\"" << (j.revolute ? "revolute" : "fixed") << "\">\n"
      << "    <parent link=\"" << j.parent << "\"/>\n"
      << "    <child link=\"" << j.child << "\"/>\n"
      << "    " << origin(j.origin) << "\n";
    if (j.revolute) {
      o << "    <axis xyz=\"" << num(j.axis.x()) << " " << num(j.axis.y()) << " " << num(j.axis.z()) << "\"/>\n"
        << "    <limit lower=\"" << num(-kPi) << "\" upper=\"" << num(kPi) << "\" effort=\"0\" velocity=\"0\"/>\n";
    }
    o << "  </joint>\n";
  }
  o << "</robot>\n";
  return o.str();
}

}  // namespace magdot::ros2
