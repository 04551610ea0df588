// magdot_bound RIG JOINT: the Cramér-Rao bound of the joint's θ (and φ) at
// θ = 0, 30, …, 120° (φ = 0) on the rig's canonical geometry, one line each:
// "theta_deg sigma_theta_deg sigma_phi_deg".
#include <cstdio>
#include <exception>

#include "common/kinematics.h"
#include "common/rig.h"
#include "common/sensor_model.h"
#include "tracking/crlb.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: magdot_bound RIG JOINT\n");
    return 2;
  }
  try {
    const magdot::Rig rig = magdot::load_rig(argv[1]);
    const magdot::Joint* j = rig.find_joint(argv[2]);
    if (!j) {
      std::fprintf(stderr, "magdot_bound: %s has no joint '%s'\n", argv[1], argv[2]);
      return 1;
    }
    const magdot::JointGeometry g = magdot::default_geometry(rig).at(j->id);
    for (double theta = 0; theta <= 120; theta += 30) {
      const magdot::tracking::AngleBound b = magdot::tracking::joint_angle_crlb(
          *rig.find_unit(j->proximal), *rig.find_unit(j->distal), *j, g.relative_pose({theta, 0.0}),
          magdot::SensorModel{});
      std::printf("%g %.9g %.9g\n", theta, b.sigma_theta_deg, b.sigma_phi_deg);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "magdot_bound: %s\n", e.what());
    return 1;
  }
  return 0;
}
