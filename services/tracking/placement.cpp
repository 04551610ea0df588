#include "tracking/placement.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tracking/crlb.h"

namespace magdot::tracking {

JointGeometry placed_geometry(const JointGeometry& base, const Placement& p) {
  JointGeometry g = base;
  g.D_mm = p.D_mm;
  g.h_mm = p.h_mm;
  if (g.dof == 2) {
    // At rest S2 sits at R12 = Rz(180°): its limb axis, turned so, points at (θ0, φ0).
    g.limb_axis = rot_z(180.0).transpose() * rot_z(p.phi0_deg) * rot_y(p.theta0_deg) * Eigen::Vector3d::UnitZ();
  }
  return g;
}

Joint placed_joint(const Joint& joint, const JointGeometry& placed) {
  Joint j = joint;
  if (j.dof == 2) j.limb_axis_in_distal = placed.limb_axis;
  return j;
}

PlacementBound placement_bound(const Unit& u1, const Unit& u2, const Joint& joint, const JointGeometry& base,
                               const Placement& p, const std::vector<Angles>& motion, const SensorModel& model) {
  const JointGeometry g = placed_geometry(base, p);
  const Joint j = placed_joint(joint, g);
  PlacementBound out;
  out.placement = p;
  double s2t = 0, s2p = 0;
  long n = 0;
  out.min_distance_mm = std::numeric_limits<double>::infinity();
  for (const Angles& a : motion) {
    const Pose pose = g.relative_pose(a);
    out.min_distance_mm = std::min(out.min_distance_mm, pose.t.norm());
    const AngleBound b = joint_angle_crlb(u1, u2, j, pose, model);
    if (!b.observable) {
      ++out.unobservable;
      continue;
    }
    s2t += b.sigma_theta_deg * b.sigma_theta_deg;
    s2p += b.sigma_phi_deg * b.sigma_phi_deg;
    ++n;
  }
  if (n) {
    out.rms_theta_deg = std::sqrt(s2t / static_cast<double>(n));
    out.rms_phi_deg = std::sqrt(s2p / static_cast<double>(n));
  }
  return out;
}

std::vector<PlacementBound> search_placements(const Unit& u1, const Unit& u2, const Joint& joint,
                                              const JointGeometry& base, const std::vector<Angles>& motion,
                                              const SensorModel& model, const PlacementLimits& lim) {
  std::vector<PlacementBound> all;
  const int steps = std::max(1, lim.steps);
  auto at = [steps](double lo, double hi, int i) { return steps == 1 ? lo : lo + (hi - lo) * i / (steps - 1); };
  std::vector<std::pair<double, double>> tilts = {{0.0, 0.0}};
  if (joint.dof == 2)
    for (double t = 15.0; t <= lim.theta0_max_deg + 1e-9; t += 15.0)
      for (double f = -180.0; f < 180.0; f += 45.0) tilts.emplace_back(t, f);
  for (int i = 0; i < steps; ++i)
    for (int k = 0; k < steps; ++k)
      for (const auto& [t0, f0] : tilts) {
        const Placement p{at(lim.D_min_mm, lim.D_max_mm, i), at(lim.h_min_mm, lim.h_max_mm, k), t0, f0};
        const PlacementBound b = placement_bound(u1, u2, joint, base, p, motion, model);
        if (b.min_distance_mm >= lim.min_gap_mm) all.push_back(b);
      }
  std::stable_sort(all.begin(), all.end(), [](const PlacementBound& a, const PlacementBound& b) {
    if ((a.unobservable > 0) != (b.unobservable > 0)) return a.unobservable == 0;
    return a.score() < b.score();
  });
  return all;
}

}  // namespace magdot::tracking
