#pragma once
// BVH (Biovision hierarchy, docs/formats.md): the body tree as the
// hierarchy, offsets from the rig in mm, the root's position from the
// skeleton; each joint's rotation in its parent as Zrotation Yrotation
// Xrotation (R = Rz Ry Rx, the rig's rpy), in the body's axes (x forward,
// y left, z up, right-handed). A segment whose origin moves in its parent
// (off its joint's centre) gets position channels too, added to its offset.
#include <string>

#include "common/kinematics.h"
#include "export/motion.h"

namespace magdot::exporting {

std::string bvh(const Body& body, const Motion& m, double frame_time_s);

}  // namespace magdot::exporting
