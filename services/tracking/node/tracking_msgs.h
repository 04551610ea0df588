#pragma once
// Between the tracker's estimates and the IDL types of magdot/joint_angles
// and magdot/magnet_pose (SPEC §6). Here, beside the tracking service, so
// that the DDS helper (services/dds) links nothing of the tracking library.
#include <cstdint>
#include <string>
#include <vector>

#include "common/rig.h"
#include "magdot_idl/magdot.h"
#include "tracking/joint_tracker.h"

namespace magdot::dds {

// `session` and `seq`: those of the proximal frame the angles come from.
msg::JointAngles joint_angles_msg(const Joint& j, double t_s, const tracking::JointEstimate& e, uint64_t session,
                                 uint64_t seq);
msg::MagnetPose magnet_pose_msg(const std::string& observer, const std::string& target, double t_s,
                                const tracking::MagnetEstimate& e);
// What each unit of a joint sees of its partner's magnet: the localiser's
// estimates where the tracker made them, else the partner's magnet placed by
// the joint solve's relative pose (no background or residual of its own:
// those fields are NaN, iterations 0). Proximal's view first.
std::vector<msg::MagnetPose> magnet_pose_msgs(const Rig& rig, const Joint& j, double t_s,
                                              const tracking::JointEstimate& e);

}  // namespace magdot::dds
