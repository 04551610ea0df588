#pragma once
// Between the stage libraries' types and the IDL types of SPEC §6.
#include <cstdint>
#include <string>
#include <vector>

#include "common/recording.h"
#include "common/rig.h"
#include "common/sensor_model.h"
#include "magdot_idl/magdot.h"

namespace magdot::dds {

// Throws Error when an id is longer than the IDL's bound (a topic would cut it).
void check_id(const std::string& id);

// Throws Error naming the rig when its units or joints outnumber the
// instances a stream holds (kMaxInstances), or an id is too long to carry.
void check_rig_fits(const Rig& rig);

// The rig's name on the topics (the calibration's key, the skeleton's
// default body id): its file's stem, cut to the limits::kMaxIdLength characters a key holds.
// Calibration and tracking both call this, so their names always agree.
std::string rig_name(const Rig& rig);

int64_t to_stamp_ns(double t_s);
// The wall clock now, in ns since the epoch (status stamps, MCAP log times).
int64_t wall_clock_ns();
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

}  // namespace magdot::dds
