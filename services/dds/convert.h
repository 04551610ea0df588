#pragma once
// Between the stage libraries' types and the IDL types of SPEC §6.
#include <cstdint>
#include <string>
#include <vector>

#include "common/recording.h"
#include "common/rig.h"
#include "common/sensor_model.h"
#include "magdot_idl/magdot.h"
#include "tracking/joint_tracker.h"

namespace magdot::dds {

// Throws Error naming the rig when its units or joints outnumber the
// instances a stream holds (kMaxInstances), or an id is too long to carry.
void check_rig_fits(const Rig& rig);

// The rig's name on the topics (the calibration's key, the skeleton's
// default body id): its file's stem, cut to the 32 characters a key holds.
// Calibration and tracking both call this, so their names always agree.
std::string rig_name(const Rig& rig);

int64_t to_stamp_ns(double t_s);
double to_seconds(int64_t stamp_ns);

// A fresh session id for a source's run: random and non-zero.
uint64_t new_session_id();

// magdot/raw: the readings as read, `clipped` set where an axis is at range.
msg::UnitFrame raw_frame_msg(const UnitFrame& f, uint64_t session, uint64_t seq, const SensorModel& model);
// magdot/calibrated: the corrected readings with their σ and clipped axes.
msg::UnitFrame calibrated_frame_msg(const UnitFrame& f, uint64_t session, uint64_t seq);
// Back to a frame, checked against the rig: an unknown unit, a sensor index
// out of range, a repeated or missing sensor (a frame holds exactly its
// unit's sensors) or a non-finite value throws Error naming the topic, the
// unit and the field (Error::key: unit, sensor, readings).
UnitFrame from_msg(const msg::UnitFrame& m, const Rig& rig, const std::string& topic);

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
