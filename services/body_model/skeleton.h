#pragma once
// The body model: every segment's pose from the joints' latest angles, by
// the body tree of the rig (`body:` key) and the same kinematics that move
// the simulator's units, so a skeleton drawn from the measured angles sits
// where the simulated body was.
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "common/geometry.h"
#include "common/kinematics.h"
#include "common/rig.h"

namespace magdot::body_model {

struct JointReading {
  double t_s = 0.0;
  Angles angles;
  double sigma_theta_deg = 0.0, sigma_phi_deg = 0.0;
  unsigned long quality = 0;
  uint64_t session = 0, seq = 0;  // the proximal unit's frame it comes from
};

struct SegmentPose {
  std::string segment;
  Pose world;  // in the body's root frame, mm
};

class Skeleton {
 public:
  // Throws Error naming the rig's `body` key when the tree is malformed.
  Skeleton(const Rig& rig, std::map<std::string, JointGeometry> geometry);
  explicit Skeleton(const Rig& rig) : Skeleton(rig, default_geometry(rig)) {}

  // Readings held per joint, the newest last: enough for a skeleton at a
  // time the slowest joint has only just reached.
  static constexpr size_t kHistory = 64;

  // Takes the reading unless the joint already holds a newer one (then
  // false: a reading that came late). Throws Error when the rig has no such
  // joint, or the angles or time are not finite.
  bool update(const std::string& joint, const JointReading& r);
  // Forgets every reading: the source started a new session, whose times
  // need not follow the old ones.
  void restart();
  // Every segment, parents first, from each joint's newest reading, or
  // from its reading nearest `t_s`; a joint without a reading holds its
  // zero pose.
  std::vector<SegmentPose> segments() const;
  std::vector<SegmentPose> segments_at(double t_s) const;
  // The joint's newest reading, or the one nearest `t_s` (the earlier of
  // two as near); nullptr before its first.
  const JointReading* reading(const std::string& joint) const;
  const JointReading* reading_at(const std::string& joint, double t_s) const;
  const std::vector<std::string>& joints() const { return joint_ids_; }
  // The newest reading's time, or nullopt before the first.
  std::optional<double> latest_t() const { return latest_; }

 private:
  const Rig& rig_;
  Body body_;
  std::vector<std::string> joint_ids_;
  const std::deque<JointReading>& history(const std::string& joint) const;
  std::vector<SegmentPose> pose(const std::map<std::string, Angles>& states) const;

  std::map<std::string, std::deque<JointReading>> readings_;
  std::optional<double> latest_;
};

}  // namespace magdot::body_model
