#pragma once
// What examples/bound prints for a rig's joint, computed by this build's
// tracking library: the tests of the installed library compare with it.
#include <cstdio>
#include <string>

#include "common/kinematics.h"
#include "common/rig.h"
#include "common/sensor_model.h"
#include "tracking/crlb.h"

namespace magdot::test {

inline std::string bound_table(const Rig& rig, const std::string& joint) {
  const Joint& j = *rig.find_joint(joint);
  const JointGeometry g = default_geometry(rig).at(joint);
  std::string out;
  char line[96];
  for (double theta = 0; theta <= 120; theta += 30) {
    const auto b = tracking::joint_angle_crlb(*rig.find_unit(j.proximal), *rig.find_unit(j.distal), j,
                                              g.relative_pose({theta, 0.0}), SensorModel{});
    std::snprintf(line, sizeof line, "%g %.9g %.9g\n", theta, b.sigma_theta_deg, b.sigma_phi_deg);
    out += line;
  }
  return out;
}

}  // namespace magdot::test
