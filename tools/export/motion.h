#pragma once
// A body's motion read for export (docs/formats.md): per frame, every
// joint's angles and every segment's pose, from a joint angles CSV (SPEC §4,
// `magdot replay` or `magdot echo magdot/joint_angles`; the segments posed
// by the body model's kinematics) or from a recorded skeleton (`magdot echo
// magdot/skeleton`; the angles by the inverse kinematics).
#include <map>
#include <string>
#include <vector>

#include "common/geometry.h"
#include "common/kinematics.h"
#include "common/rig.h"

namespace magdot::exporting {

struct MotionFrame {
  double t_s = 0.0;
  std::map<std::string, Angles> angles;  // every joint of the rig
  std::map<std::string, Pose> segments;  // every segment, in the root's frame (mm)
};

struct Motion {
  std::vector<MotionFrame> frames;  // in time order
  // Angles CSV only: frames before every joint had a row (left out), and
  // joint values a frame took from the joint's previous row.
  long skipped_frames = 0, held_values = 0;
};

// Throws Error naming the file, line and column of bad input: an unknown
// joint or segment, a frame without every segment, a second body, time
// going back, no frame at all.
Motion read_motion(const Rig& rig, const Body& body, const std::string& path);

// The frame time of evenly spaced frames (s); throws Error naming the two
// frames where the spacing breaks by more than 1 % (BVH needs one).
double frame_time(const Motion& m, const std::string& path);

}  // namespace magdot::exporting
