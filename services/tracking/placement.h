#pragma once
// Placement design (`magdot place`): where to mount a joint's two units so
// the Cramér-Rao bound of its angles is least over the joint's range of
// motion. A placement is the distance D between the units and the offset h
// of the joint from them (SPEC §2's canonical geometry), and for a 2-DoF
// joint the working direction (θ0, φ0) at which the units sit in their rest
// pose, face to face: the distal unit mounted turned so that the limb points
// there when the units are at rest.
#include <cmath>
#include <vector>

#include "common/geometry.h"
#include "common/kinematics.h"
#include "common/rig.h"
#include "common/sensor_model.h"

namespace magdot::tracking {

struct Placement {
  double D_mm = 36.0, h_mm = 25.0;
  double theta0_deg = 0.0, phi0_deg = 0.0;  // 2-DoF: the working direction at rest
};

struct PlacementBound {
  Placement placement;
  double rms_theta_deg = 0.0, rms_phi_deg = 0.0;  // over the motion
  long unobservable = 0;                         // frames where the angles are not observable
  double min_distance_mm = 0.0;                  // the units' nearest approach over the motion
  // The figure placements are ranked by: √(mean σθ² + mean σφ²).
  double score() const { return std::sqrt(rms_theta_deg * rms_theta_deg + rms_phi_deg * rms_phi_deg); }
};

// The joint and geometry of `base` with the placement `p`: D and h, and for
// a 2-DoF joint the limb axis in S2 that points at (θ0, φ0) at rest.
JointGeometry placed_geometry(const JointGeometry& base, const Placement& p);
Joint placed_joint(const Joint& joint, const JointGeometry& placed);

// The RMS per-frame bound (the free solve's, tracking/crlb.h) over the
// joint's angles `motion` with the placement `p`.
PlacementBound placement_bound(const Unit& proximal, const Unit& distal, const Joint& joint,
                               const JointGeometry& base, const Placement& p, const std::vector<Angles>& motion,
                               const SensorModel& model);

struct PlacementLimits {
  double D_min_mm = 30.0, D_max_mm = 60.0;
  double h_min_mm = 15.0, h_max_mm = 40.0;
  double theta0_max_deg = 90.0;  // 2-DoF: how far the distal unit may be turned
  int steps = 5;                 // grid points per length range
  // The units' centres never nearer than this over the motion (mm): they
  // are boards on the skin, and may not run into each other.
  double min_gap_mm = 30.0;
};

// Every placement of a grid within the limits (θ0 in steps of 15°, φ0 of
// 45°) whose units keep the gap, best first; those with unobservable frames
// after all the others.
std::vector<PlacementBound> search_placements(const Unit& proximal, const Unit& distal, const Joint& joint,
                                              const JointGeometry& base, const std::vector<Angles>& motion,
                                              const SensorModel& model, const PlacementLimits& limits);

}  // namespace magdot::tracking
