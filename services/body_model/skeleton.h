#pragma once
// The body model: every segment's pose from the joints' latest angles, by
// the body tree of the rig (`body:` key) and the same kinematics that move
// the simulator's units, so a skeleton drawn from the measured angles sits
// where the simulated body was.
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
  JointState angles;
  double sigma_theta_deg = 0.0, sigma_phi_deg = 0.0;
  unsigned long quality = 0;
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

  // Takes the reading unless the joint already holds a newer one (then
  // false: a reading that came late). Throws Error when the rig has no such
  // joint, or the angles or time are not finite.
  bool update(const std::string& joint, const JointReading& r);
  // Forgets every reading: the source started a new session, whose times
  // need not follow the old ones.
  void restart();
  // Every segment, parents first; a joint without a reading holds its zero pose.
  std::vector<SegmentPose> segments() const;
  const std::optional<JointReading>& reading(const std::string& joint) const;
  const std::vector<std::string>& joints() const { return joint_ids_; }
  // The newest reading's time, or nullopt before the first.
  std::optional<double> latest_t() const { return latest_; }
  // How many joints have a reading newer than `t_s`.
  size_t updated_since(double t_s) const;

 private:
  const Rig& rig_;
  Body body_;
  std::vector<std::string> joint_ids_;
  std::map<std::string, std::optional<JointReading>> readings_;
  std::optional<double> latest_;
};

}  // namespace magdot::body_model
